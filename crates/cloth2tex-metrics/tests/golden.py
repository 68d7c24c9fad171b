"""Golden values of tests/skimage.rs, computed once with scikit-image 0.26
(`python golden.py` in a venv with scikit-image and numpy)."""
import numpy as np
from skimage.metrics import structural_similarity, peak_signal_noise_ratio

W, H = 40, 30
y, x, c = np.meshgrid(np.arange(H), np.arange(W), np.arange(3), indexing="ij")
a = ((x * 7 + y * 13 + c * 50 + (x * y) % 31) % 256).astype(np.uint8)
b = np.clip(a.astype(int) + (x * 31 + y * 17 + c * 7) % 41 - 20, 0, 255).astype(np.uint8)
mask = (x[..., 0] >= 8) & (x[..., 0] < 30) & (y[..., 0] >= 5) & (y[..., 0] < 25)

kw = dict(gaussian_weights=True, sigma=1.5, use_sample_covariance=False, data_range=255, channel_axis=-1)
s, smap = structural_similarity(a, b, full=True, **kw)
print("ssim", repr(s))
print("ssim_masked", repr(smap.mean(axis=-1)[mask].mean()))
print("psnr", repr(peak_signal_noise_ratio(a, b, data_range=255)))
d = (a.astype(float) - b.astype(float))[mask]
print("psnr_masked", repr(10 * np.log10(255**2 / (d**2).mean())))
