"""Optional ControlNet-canny texture generation from a LOCAL model directory.

Nothing is downloaded: the directory must already hold either
  * a whole saved StableDiffusionControlNetPipeline (model_index.json), or
  * `controlnet/` (a ControlNetModel) and `base/` (a Stable Diffusion pipeline).
When the directory or the libraries are missing, `generate` returns None and
the reason, and the caller falls back to the procedural family.
"""

from pathlib import Path

import cv2
import numpy as np

from .layout import CANNY_HIGH, CANNY_LOW

# Stable Diffusion 1.x works at 512 x 512.
SD_SIZE = 512

FAMILY_PROMPTS = {
    "solid": "plain {c0} cotton jersey fabric",
    "stripes": "{c0} and {c1} striped fabric",
    "checks": "{c0} and {c1} plaid check fabric",
    "dots": "{c1} polka dots on {c0} fabric",
    "floral": "{c0} fabric with a {c1} floral print",
    "camouflage": "camouflage print fabric in {c0} and {c1}",
    "gradient": "ombre dip-dyed fabric from {c0} to {c1}",
    "knit": "{c0} knitted wool sweater texture",
    "denim": "{c0} denim twill fabric",
    "colour_block": "colour block garment in {c0} and {c1}",
    "graphic": "{c0} t-shirt fabric with a {c1} printed graphic on the chest",
    "trims": "{c0} garment with {c1} ribbed trims on collar, cuffs and hem",
}


def prompt_for(meta):
    """A text prompt describing the procedural choice (family and colour names)."""
    names = [c["name"].replace("_", " ") for c in meta.get("palette", [])] or ["white"]
    names += names[:1]
    template = FAMILY_PROMPTS.get(meta["family"], "{c0} fabric")
    return ("flat lay garment sewing pattern texture, " + template.format(c0=names[0], c1=names[1])
            + ", seamless, high detail, product photo, even lighting")


def control_image(mask):
    """Canny edge map of the UV mask at SD resolution, as a 3-channel uint8 image."""
    grey = mask.astype(np.uint8) * 255
    grey = cv2.resize(grey, (SD_SIZE, SD_SIZE), interpolation=cv2.INTER_AREA)
    grey = np.where(grey > 127, 255, 0).astype(np.uint8)
    edges = cv2.Canny(grey, CANNY_LOW, CANNY_HIGH)
    return np.repeat(edges[..., None], 3, axis=2)


def _load_pipeline(model_dir, torch, diffusers):
    """Load the pipeline from model_dir (local files only)."""
    dtype = torch.float16 if torch.cuda.is_available() else torch.float32
    common = {"local_files_only": True, "torch_dtype": dtype}
    if (model_dir / "model_index.json").is_file():
        return diffusers.StableDiffusionControlNetPipeline.from_pretrained(str(model_dir), **common)
    if (model_dir / "controlnet").is_dir() and (model_dir / "base").is_dir():
        controlnet = diffusers.ControlNetModel.from_pretrained(str(model_dir / "controlnet"), **common)
        return diffusers.StableDiffusionControlNetPipeline.from_pretrained(
            str(model_dir / "base"), controlnet=controlnet, safety_checker=None,
            requires_safety_checker=False, **common)
    raise FileNotFoundError("no model_index.json, nor controlnet/ and base/ subfolders")


def generate(model_dir, mask, meta, size, steps=20):
    """Run ControlNet-canny on the mask's edge map; returns (uint8 RGB or None, reason)."""
    model_dir = Path(model_dir)
    if not model_dir.is_dir():
        return None, f"{model_dir} is not a directory"
    try:
        import torch
        import diffusers
        from PIL import Image
    except ImportError as error:
        return None, f"cannot import {error.name} ({error})"
    try:
        pipe = _load_pipeline(model_dir, torch, diffusers)
    except Exception as error:  # any loading failure is reported, never hidden
        return None, f"cannot load a ControlNet pipeline from {model_dir}: {error}"
    device = "cuda" if torch.cuda.is_available() else "cpu"
    pipe = pipe.to(device)
    prompt = prompt_for(meta)
    generator = torch.Generator(device=device).manual_seed(int(meta["seed"]))
    result = pipe(prompt, image=Image.fromarray(control_image(mask)),
                  negative_prompt="person, model, mannequin, shadow, wrinkles, text watermark",
                  num_inference_steps=steps, generator=generator, height=SD_SIZE, width=SD_SIZE)
    image = np.asarray(result.images[0].convert("RGB"))
    if image.shape[0] != size:
        image = cv2.resize(image, (size, size), interpolation=cv2.INTER_CUBIC)
    meta["controlnet"] = {"model_dir": str(model_dir), "prompt": prompt, "steps": steps,
                          "device": device}
    return image, "ok"
