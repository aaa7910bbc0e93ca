"""halleyvs.DotTracker (dot_tracker.h) on numpy frames: three white discs on black moving across the image against their
drawn centres, the cube sequence of visp-images-data against the C++ test's hand-checked centroids (skipped when it is
absent), and the bad inputs with the messages that name them."""
import os

import numpy as np
import pytest

import halleyvs


def discs(centres, radius=6.0, shape=(120, 160)):
    """A uint8 frame of white discs (255) on black, each pixel white when its centre is within `radius` of a centre."""
    v, u = np.mgrid[0 : shape[0], 0 : shape[1]]
    img = np.zeros(shape, np.uint8)
    for cu, cv in centres:
        img[(u - cu) ** 2 + (v - cv) ** 2 <= radius**2] = 255
    return img


def test_three_moving_discs_are_tracked_at_their_centres():
    """The discs move by 3 px a frame with a turn; a disc's pixel centroid is its centre (its pixel set is symmetric
    about a centre on the pixel grid), so every tracked centroid is its disc's centre to 1e-9 px."""
    start = np.array([[40.0, 40.0], [90.0, 40.0], [40.0, 80.0]])
    tracker = halleyvs.DotTracker()
    tracker.init_tracking(discs(start), start + 1.0)  # a seed inside each disc
    assert np.allclose(tracker.cogs, start, atol=1e-9)
    for k in range(1, 12):
        now = start + [3.0 * k, 1.0 * (k % 3)]
        got = tracker.track(discs(now))
        assert got.shape == (3, 2) and got.dtype == np.float64
        assert np.allclose(got, now, atol=1e-9), (k, got, now)
    assert tracker.recoveries >= 0


def read_pgm(path):
    with open(path, "rb") as f:
        data = f.read()
    magic, size, maxval, pixels = data.split(b"\n", 3)
    w, h = map(int, size.split())
    assert magic == b"P5" and maxval == b"255"
    return np.frombuffer(pixels[: w * h], np.uint8).reshape(h, w)


def test_the_cube_sequence_at_frame_step_six():
    """The four corner dots of ViSP's cube sequence every 6 frames (plain vpDot2 lands on a neighbour at frame 24): at
    rest from frame 70 on, the hand-checked centroids of tests/test_dot_tracker.cpp within 0.5 px."""
    folder = os.path.join(os.environ.get("HVS_VISP_IMAGES_DIR", ""), "cube")
    if not os.path.exists(os.path.join(folder, "image.0000.pgm")):
        pytest.skip(f"no cube sequence in {folder} (install visp-images-data)")
    frame = lambda k: read_pgm(os.path.join(folder, f"image.{k:04d}.pgm"))  # noqa: E731
    tracker = halleyvs.DotTracker()
    tracker.init_tracking(frame(0), [[193, 87], [240, 83], [243, 128], [196, 132]])
    for k in range(6, 80, 6):
        got = tracker.track(frame(k))
    checked = np.array([[134.6, 80.8], [195.8, 79.0], [212.2, 129.9], [148.1, 133.7]])
    assert np.all(np.hypot(*(got - checked).T) < 0.5), got


def test_bad_inputs_name_the_value():
    img = discs([[40.0, 40.0]])
    tracker = halleyvs.DotTracker()
    with pytest.raises(ValueError, match="initTracking.. was not called"):
        tracker.track(img)
    with pytest.raises(ValueError, match=r"image: expected an \(H, W\) uint8 array, got float64 of shape \(120, 160\)"):
        tracker.init_tracking(img.astype(float), [[40, 40]])
    with pytest.raises(ValueError, match=r"image: expected an \(H, W\) uint8 array, got uint8 of shape \(120, 160, 3\)"):
        tracker.init_tracking(np.zeros((120, 160, 3), np.uint8), [[40, 40]])
    with pytest.raises(ValueError, match=r"seeds: expected shape \(N, 2\), got \(3,\)"):
        tracker.init_tracking(img, [40, 40, 1])
    with pytest.raises(ValueError, match="the seed of dot 1 is outside the 160 x 120 image"):
        tracker.init_tracking(img, [[200, 40]])
    params = halleyvs.DotTrackerParams()
    params.lost_frames = 1
    tracker = halleyvs.DotTracker(params)
    tracker.init_tracking(img, [[40, 40]])
    # A black frame: the dot is hidden (its prediction returned) for lost_frames frames, then lost.
    assert np.allclose(tracker.track(np.zeros((120, 160), np.uint8)), [[40.0, 40.0]])
    assert tracker.visible.dtype == np.bool_ and not tracker.visible[0]
    assert tracker.status[0]["hidden_frames"] == 1
    with pytest.raises(ValueError, match="dot 1 hidden for 2 frames"):
        tracker.track(np.zeros((120, 160), np.uint8))
    assert np.allclose(tracker.cogs, [[40.0, 40.0]])  # the last state kept
    assert tracker.track(img)[0] == pytest.approx([40.0, 40.0], abs=0.01)
    assert tracker.visible[0] and tracker.fallbacks == 0
    params = halleyvs.DotTrackerParams()
    params.sigma_forget = 0.0
    with pytest.raises(ValueError, match=r"sigma_forget must be in \(0, 1\], got 0"):
        halleyvs.DotTracker(params)


def covered_discs(centres, radius=6.0, shape=(120, 160), n=16):
    """A uint8 frame whose pixels integrate the light: 255 times the part of each pixel (n x n samples) the discs cover."""
    v, u = np.mgrid[0 : shape[0] * n, 0 : shape[1] * n]
    x, y = (u + 0.5) / n - 0.5, (v + 0.5) / n - 0.5
    inside = np.zeros(x.shape, bool)
    for cu, cv in centres:
        inside |= (x - cu) ** 2 + (y - cv) ** 2 <= radius**2
    return np.rint(255.0 * inside.reshape(shape[0], n, shape[1], n).mean(axis=(1, 3))).astype(np.uint8)


def test_the_gray_level_centroid_is_the_disc_centre_off_the_pixel_grid():
    """Discs centred off the pixel grid, on pixels that integrate the light: the gray-level centroid (the default) is each
    centre to 0.01 px; vpDot2's binarised one (gray_level_centroid False) is further off."""
    centres = np.array([[40.3, 40.7], [90.55, 41.2], [39.8, 80.35]])
    img = covered_discs(centres)
    gray = halleyvs.DotTracker()
    assert halleyvs.DotTrackerParams().gray_level_centroid
    gray.init_tracking(img, centres)
    params = halleyvs.DotTrackerParams()
    params.gray_level_centroid = False
    binary = halleyvs.DotTracker(params)
    binary.init_tracking(img, centres)
    e_gray = np.hypot(*(gray.track(img) - centres).T).max()
    e_binary = np.hypot(*(binary.track(img) - centres).T).max()
    assert e_gray < 0.01, e_gray
    assert e_binary > 5 * e_gray, (e_binary, e_gray)
    params.centroid_margin_px = 1.5
    with pytest.raises(ValueError, match="centroid_margin_px must be a finite number >= 2, got 1.5"):
        halleyvs.DotTracker(params)
