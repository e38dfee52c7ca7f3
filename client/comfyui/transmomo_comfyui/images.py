"""PNG files as ComfyUI's IMAGE: a torch tensor [B, H, W, 3], float32 in [0, 1] (RGB)."""

import io


def png_batch_to_image(pngs):
    """The PNG files (bytes, every one the same size) as one IMAGE batch. Needs torch, numpy and
    Pillow, which every ComfyUI installation has."""
    import numpy as np
    import torch
    from PIL import Image

    if not pngs:
        raise ValueError("no frames to make an IMAGE batch of")
    frames = []
    for i, png in enumerate(pngs):
        with Image.open(io.BytesIO(png)) as im:
            rgb = np.asarray(im.convert("RGB"), dtype=np.float32) / 255.0
        if frames and rgb.shape != frames[0].shape:
            raise ValueError(f"frame {i} is {rgb.shape[1]}x{rgb.shape[0]}, frame 0 "
                             f"{frames[0].shape[1]}x{frames[0].shape[0]}")
        frames.append(rgb)
    return torch.from_numpy(np.stack(frames))
