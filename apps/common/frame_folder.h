// The folder an app saves its frames into (hvs-lab-simulator --save-frames DIR). Header-only.
//
// The folder is created if it is missing (one level: its parent must exist); a path that is not a folder is refused.
// Each file goes to DIR/name through hvs::writeFileAtomically() (whole or not at all, output_file.h), and only to a
// new name or over a regular file: an existing symbolic link, FIFO, device or folder of that name is refused
// (hvs::Exception, ioError, naming it), so that nothing outside DIR is written and nothing but a file is replaced.
// Images are PNG, encoded in memory by OpenCV's encoder (cv::imencode); vpImageIo would write to the path itself.
#pragma once

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include <sys/stat.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>

#include <halleyvs/exception.h>
#include <halleyvs/output_file.h>

namespace hvs_apps {

class FrameFolder
{
public:
  /// Creates `dir` if it is missing. Throws hvs::Exception (ioError) naming it if it cannot be made or is not a folder.
  explicit FrameFolder(const std::string &dir) : dir_(dir)
  {
    if (dir_.empty())
      throw hvs::Exception(vpException::ioError, "the frames' folder: empty path");
    if (mkdir(dir_.c_str(), 0777) != 0 && errno != EEXIST)
      throw hvs::Exception(vpException::ioError,
                           dir_ + ": cannot create the frames' folder (" + std::strerror(errno) + ")");
    struct stat st {
    };
    if (stat(dir_.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      throw hvs::Exception(vpException::ioError, dir_ + ": not a folder");
  }

  /// DIR/name. Precondition: name is a plain file name (no '/').
  std::string path(const std::string &name) const { return dir_ + "/" + name; }

  /// Writes `bytes` to DIR/name (see the file comment). Throws hvs::Exception (ioError) naming the path.
  void write(const std::string &name, const std::string &bytes) const
  {
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
      throw hvs::Exception(vpException::badValue, "the frames' folder: not a plain file name: '" + name + "'");
    const std::string p = path(name);
    struct stat st {
    };
    if (lstat(p.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      throw hvs::Exception(vpException::ioError, p + ": exists and is not a regular file; not replaced");
    hvs::writeFileAtomically(p, bytes);
  }

  /// Writes I as a PNG (8-bit RGB) to DIR/name. Throws hvs::Exception (ioError) naming the path.
  void writePng(const std::string &name, const vpImage<vpRGBa> &I) const
  {
    cv::Mat m(static_cast<int>(I.getHeight()), static_cast<int>(I.getWidth()), CV_8UC3);
    for (unsigned int r = 0; r < I.getHeight(); ++r)
      for (unsigned int c = 0; c < I.getWidth(); ++c) {
        const vpRGBa &p = I[r][c];
        m.at<cv::Vec3b>(static_cast<int>(r), static_cast<int>(c)) = cv::Vec3b(p.B, p.G, p.R); // OpenCV's BGR
      }
    std::vector<unsigned char> buf;
    if (!cv::imencode(".png", m, buf))
      throw hvs::Exception(vpException::ioError, path(name) + ": cannot encode the PNG image");
    write(name, std::string(buf.begin(), buf.end()));
  }

private:
  std::string dir_;
};

} // namespace hvs_apps
