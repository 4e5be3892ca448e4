"""Image files and image comparison, without a render window: PNG and JPEG writing (atomic) and PSNR."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from dimerbase.errors import DimervizError

__all__ = ["IMAGE_SUFFIXES", "write_image", "psnr"]


IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg")


def write_image(path: Path, img: np.ndarray) -> None:
    """PNG or JPEG (quality 95) by ``path``'s suffix, via VTK's writers, atomically; any other suffix
    is refused (a .jpg of PNG bytes opens nowhere it should)."""
    import vtk
    from vtk.util.numpy_support import numpy_to_vtk

    from dimerbase.atomic import atomic_path

    path = Path(path)
    kind = path.suffix.lower()
    if kind not in IMAGE_SUFFIXES:
        raise DimervizError(f"{path}: an image file name ends in {', '.join(IMAGE_SUFFIXES)}")
    h, w = img.shape[:2]
    data = vtk.vtkImageData()
    data.SetDimensions(w, h, 1)
    rgb = img[..., :3] if kind != ".png" else img  # JPEG has no alpha
    arr = numpy_to_vtk(np.ascontiguousarray(rgb[::-1]).reshape(-1, rgb.shape[2]), deep=True)
    data.GetPointData().SetScalars(arr)
    with atomic_path(path, f"{kind}.tmp") as tmp:
        if kind == ".png":
            wr = vtk.vtkPNGWriter()
        else:
            wr = vtk.vtkJPEGWriter()
            wr.SetQuality(95)
        wr.SetFileName(tmp)
        wr.SetInputData(data)
        wr.Write()
        if os.path.getsize(tmp) == 0:
            raise DimervizError(f"{path}: the image could not be written")


def psnr(image: np.ndarray, reference: np.ndarray, background: tuple[int, int, int] = (255, 255, 255)) -> float:
    """Foreground PSNR (dB) of ``image`` against ``reference``: pixels that are foreground in either.

    Both (H, W, 3) uint8. Infinite when identical on the foreground.
    """
    a = image[..., :3].astype(float)
    b = reference[..., :3].astype(float)
    bg = np.asarray(background, float)
    fg = np.any(a != bg, axis=-1) | np.any(b != bg, axis=-1)
    if not fg.any():
        raise DimervizError("psnr: both images are blank")
    mse = np.mean((a[fg] - b[fg]) ** 2)
    return float("inf") if mse == 0 else float(10 * np.log10(255.0**2 / mse))
