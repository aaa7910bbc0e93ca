// ViSP's recorded `cube` sequence (Debian's visp-images-data; the folder is the CMake cache variable
// HALLEYVS_VISP_IMAGES_DIR, given to the test as HVS_VISP_IMAGES_DIR): 80 frames of 384 x 288 px. The path of frame
// k, whether the sequence is there, and the skip that says so when it is not.
#pragma once

#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>

namespace hvs_test {

inline std::string cubeFrame(int k)
{
  std::ostringstream s;
  s << HVS_VISP_IMAGES_DIR << "/cube/image." << std::setw(4) << std::setfill('0') << k << ".pgm";
  return s.str();
}

inline bool haveCube()
{
  return std::ifstream(cubeFrame(0)).good();
}

} // namespace hvs_test

#define HVS_REQUIRE_CUBE()                                                                                             \
  if (!hvs_test::haveCube())                                                                                           \
  GTEST_SKIP() << "the cube sequence is not at " << hvs_test::cubeFrame(0)                                             \
               << " (install visp-images-data, or configure with -DHALLEYVS_VISP_IMAGES_DIR=<ViSP-images>)"
