"""GIST: shape, the documented order of the 512 values, invariances, the filter bank."""
from __future__ import annotations

import math

import numpy as np
import pytest

from visilab.localization import gabor_bank, gist_descriptor, gist_descriptors
from visilab.localization import gist as gist_module


def grating(direction: str, cycles_per_pixel: float, quadrant: tuple[int, int] | None = None, size: int = 256):
    y, x = np.mgrid[0:size, 0:size].astype(np.float64)
    coord = x if direction == "x" else y
    image = 128 + 100 * np.cos(2 * math.pi * cycles_per_pixel * coord)
    if quadrant is not None:
        mask = np.zeros((size, size), dtype=bool)
        r, c = quadrant
        half = size // 2
        mask[r * half:(r + 1) * half, c * half:(c + 1) * half] = True
        image = np.where(mask, image, 128.0)
    return image


def test_shape_and_dtype_for_grey_and_colour_of_any_size():
    rng = np.random.default_rng(0)
    for image in (rng.random((37, 91)) * 255, rng.integers(0, 256, (300, 200, 3), dtype=np.uint8)):
        d = gist_descriptor(image)
        assert d.shape == (512,) and d.dtype == np.float32 and np.isfinite(d).all()


def test_order_orientation_and_grid_cell():
    """A grating varying along x in the top-left quadrant: orientation 0, cells (0..1, 0..1)."""
    scale = 2
    f = 0.3 / 1.85**scale
    d = gist_descriptor(grating("x", f, quadrant=(0, 0))).reshape(4, 8, 4, 4)
    energy_by_orientation = d[scale].sum(axis=(1, 2))
    assert int(np.argmax(energy_by_orientation)) == 0
    assert int(np.argmax(d.sum(axis=(1, 2, 3)))) == scale
    cells = d[scale, 0]
    assert cells[:2, :2].min() > 2 * cells[2:, 2:].max()

    d = gist_descriptor(grating("y", f, quadrant=(1, 1))).reshape(4, 8, 4, 4)
    assert int(np.argmax(d[scale].sum(axis=(1, 2)))) == 4
    cells = d[scale, 4]
    assert cells[2:, 2:].min() > 2 * cells[:2, :2].max()


def test_invariant_to_brightness_and_contrast():
    rng = np.random.default_rng(1)
    image = rng.random((120, 160)) * 100 + 50
    np.testing.assert_allclose(gist_descriptor(image), gist_descriptor(0.5 * image + 20), rtol=1e-4, atol=1e-6)


def test_colour_counts_as_mean_of_channels():
    rng = np.random.default_rng(2)
    colour = rng.random((64, 64, 3)) * 255
    np.testing.assert_allclose(gist_descriptor(colour), gist_descriptor(colour.mean(axis=2)), rtol=1e-5, atol=1e-6)


def test_nearly_invariant_to_image_size():
    import cv2

    big = cv2.GaussianBlur(np.random.default_rng(3).random((512, 512)).astype(np.float32) * 255, (0, 0), 3)
    small = cv2.resize(big, (256, 256), interpolation=cv2.INTER_AREA)
    a, b = gist_descriptor(big), gist_descriptor(small)
    assert np.linalg.norm(a - b) < 0.02 * np.linalg.norm(a)
    other = gist_descriptor(cv2.GaussianBlur(np.random.default_rng(4).random((256, 256)).astype(np.float32) * 255, (0, 0), 3))
    assert np.linalg.norm(a - b) < 0.2 * np.linalg.norm(a - other)


def test_batch_equals_one_by_one():
    rng = np.random.default_rng(5)
    images = [rng.random((50 + 10 * i, 70)) * 255 for i in range(5)]
    batch = gist_descriptors(images, batch_size=2)
    for image, row in zip(images, batch):
        np.testing.assert_allclose(row, gist_descriptor(image), rtol=1e-5, atol=1e-7)


def test_filter_bank_matches_a_scalar_evaluation_of_the_lmgist_formula():
    """createGabor written out bin by bin with math.atan2/hypot, in MATLAB's shifted layout."""
    n = 32
    bank = gabor_bank(n)
    assert bank.shape == (32, n, n)
    shifted = np.fft.fftshift(bank, axes=(1, 2))  # row i <-> fy = i - n/2, as meshgrid(-n/2:n/2-1)
    for s in range(4):
        for j in range(8):
            for i in range(n):
                for k in range(n):
                    fx, fy = k - n // 2, i - n // 2
                    fr = math.hypot(fx, fy)
                    t = math.atan2(fy, fx) + math.pi / 8 * j
                    if t < -math.pi:
                        t += 2 * math.pi
                    elif t > math.pi:
                        t -= 2 * math.pi
                    expected = math.exp(-10 * 0.35 * (fr / n / (0.3 / 1.85**s) - 1) ** 2 - 2 * 1.0 * math.pi * t**2)
                    assert shifted[s * 8 + j, i, k] == pytest.approx(expected, rel=1e-5, abs=1e-30)


def test_filter_peaks_where_documented():
    n = 320
    bank = gabor_bank(n)
    f = np.fft.fftfreq(n)
    for s in range(4):
        for j in range(8):
            k, m = np.unravel_index(np.argmax(bank[s * 8 + j]), (n, n))
            radius = math.hypot(f[k], f[m])
            assert radius == pytest.approx(0.3 / 1.85**s, abs=1.5 / n)
            angle = math.atan2(f[k], f[m])
            assert math.cos(angle - (-j * math.pi / 8)) > 0.98


def test_prefilter_lowpass_equals_the_fft_gaussian():
    """The band-limited matmuls give the reference low-pass: FFT, times exp(-(fx^2 + fy^2) / s1^2), inverse FFT."""
    rng = np.random.default_rng(5)
    x = np.log1p(rng.random((2, 266, 266)) * 255).astype(np.float32)
    s1 = gist_module.FC_PREFILTER / math.sqrt(math.log(2.0))
    f = np.fft.fftfreq(266, 1.0 / 266)
    gaussian = np.exp(-(f[:, None] ** 2 + f[None, :] ** 2) / s1**2)
    expected = np.fft.ifft2(np.fft.fft2(x.astype(np.float64)) * gaussian).real
    np.testing.assert_allclose(gist_module._lowpass(x), expected, atol=5e-6)


def test_fast_gabor_stage_equals_plain_inverse_ffts():
    """The pruned two-pass inverse FFT gives the plain ifft2(spectrum * filter) result."""
    rng = np.random.default_rng(6)
    pre = gist_module._prefilter(np.stack([gist_module._to_grey(rng.random((256, 256)) * 255)]))
    fast = gist_module._gist_of_prefiltered(pre)[0].reshape(32, 4, 4)
    padded = np.pad(pre[0], 32, mode="symmetric")
    spectrum = np.fft.fft2(padded)
    bank = gabor_bank(320).astype(np.float64)
    for f in range(32):
        mag = np.abs(np.fft.ifft2(spectrum * bank[f]))[32:288, 32:288]
        expected = mag.reshape(4, 64, 4, 64).mean(axis=(1, 3))
        np.testing.assert_allclose(fast[f], expected, rtol=2e-3, atol=1e-5)


def test_decimated_gabor_stage_without_decimation_is_the_exact_stage():
    """Step 1 everywhere: the folding and phase machinery alone, no sampling approximation."""
    rng = np.random.default_rng(7)
    pre = gist_module._prefilter(np.stack([gist_module._to_grey(rng.random((256, 256)) * 255) for _ in range(2)]))
    np.testing.assert_allclose(gist_module._gist_of_prefiltered_decimated(pre, (1, 1, 1, 1)),
                               gist_module._gist_of_prefiltered(pre), rtol=1e-4, atol=1e-7)


def test_default_fast_path_stays_close_to_the_exact_reference():
    """Decimated sampling (the default) vs every pixel (exact=True): measured bounds, with margin.

    On the Gardens Point and RTAB-Map frames the descriptors move by at most 1.2% of their
    norm; on these synthetic scenes by less.
    """
    from helpers import scene

    images = [scene(seed, size=(320, 240)) for seed in range(6)] + [np.random.default_rng(8).random((256, 256)) * 255]
    fast, exact = gist_descriptors(images), gist_descriptors(images, exact=True)
    relative = np.linalg.norm(fast - exact, axis=1) / np.linalg.norm(exact, axis=1)
    assert relative.max() < 0.02
    assert np.abs(fast - exact).max() < 0.02 * exact.max()
    np.testing.assert_allclose(gist_descriptor(images[0], exact=True), exact[0], rtol=1e-5, atol=1e-7)


def test_rejects_bad_images():
    with pytest.raises(ValueError, match="shape"):
        gist_descriptor(np.zeros((4, 4, 2)))
    with pytest.raises(ValueError, match="non-finite"):
        gist_descriptor(np.full((8, 8), np.nan))
    # One bad pixel, in a frame that is shrunk and in one that is enlarged to 256 x 256.
    for shape, bad in (((540, 960), np.nan), ((540, 960), np.inf), ((100, 80), -np.inf)):
        image = np.random.default_rng(0).random(shape)
        image[shape[0] // 3, shape[1] // 2] = bad
        with pytest.raises(ValueError, match="non-finite"):
            gist_descriptor(image)
