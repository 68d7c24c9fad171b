"""The Python package against the command line it shares its library with.

The `cloth2tex` binary (``$CLOTH2TEX_BIN``, else the workspace's
``target/debug/cloth2tex``) writes the built-in example's photos and fits
them; the package must give the same texture from paths, PIL images and
arrays.
"""

import json
import os
import secrets
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import cloth2tex

ROOT = Path(__file__).resolve().parents[3]
BIN = Path(os.environ.get("CLOTH2TEX_BIN", ROOT / "target" / "debug" / "cloth2tex"))
STEPS = 20


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    """The example's inputs and the command line's fit of them."""
    if not BIN.is_file():
        pytest.skip(f"SKIPPED: no cloth2tex binary at {BIN} (cargo build -p cloth2tex-cli)")
    base = tmp_path_factory.mktemp("example")
    made = subprocess.run([BIN, "fit", "--example", "tshirt", "--out", base / "made", "--steps", "0", "--inpaint", "none", "--quiet"], capture_output=True, text=True)
    assert made.returncode == 0, made.stderr
    inputs = base / "made" / "inputs"
    cli = base / "cli"
    args = [BIN, "fit", "--front", inputs / "front.png", "--back", inputs / "back.png", "--front-landmarks", inputs / "front_landmarks.json"]
    args += ["--back-landmarks", inputs / "back_landmarks.json", "--category", "tshirt", "--steps", str(STEPS), "--out", cli, "--quiet"]
    fitted = subprocess.run(args, capture_output=True, text=True)
    assert fitted.returncode == 0, fitted.stderr
    return inputs, cli


def fit_example(inputs, front, back, steps=STEPS, **options):
    landmarks = {f"{v}_landmarks": inputs / f"{v}_landmarks.json" for v in ("front", "back")}
    return cloth2tex.fit(front, back, "tshirt", steps=steps, **landmarks, **options)


def test_paths_give_the_command_lines_texture(example):
    inputs, cli = example
    garment = fit_example(inputs, inputs / "front.png", inputs / "back.png")
    assert np.array_equal(garment.texture, np.asarray(Image.open(cli / "texture.png").convert("RGBA")))
    assert np.array_equal(garment.texture_coarse, np.asarray(Image.open(cli / "texture_coarse.png").convert("RGBA")))
    report = garment.report
    assert report["template"] == "tshirt" and report["iou"] == json.loads((cli / "report.json").read_text())["iou"]
    assert garment.vertices.shape[1] == 3 and garment.faces.max() < len(garment.vertices)
    assert garment.face_uvs.shape == garment.faces.shape and garment.face_uvs.max() < len(garment.uvs)
    render = garment.render("back")
    assert render.shape == np.asarray(Image.open(inputs / "back.png")).shape[:2] + (4,)
    assert garment.glb()[:4] == b"glTF"


def test_pil_images_and_arrays_give_the_same_texture(example):
    inputs, cli = example
    want = np.asarray(Image.open(cli / "texture.png").convert("RGBA"))
    pil = [Image.open(inputs / f"{v}.png") for v in ("front", "back")]
    assert np.array_equal(fit_example(inputs, *pil).texture, want)
    # The example's photos are RGBA: their alpha is the mask.
    arrays = [np.asarray(p) for p in pil]
    assert all(a.shape[2] == 4 for a in arrays)
    assert np.array_equal(fit_example(inputs, *arrays).texture, want)


def test_masks_as_arrays_are_the_masks_as_files(example):
    inputs, cli = example
    masks = [cli / f"{v}_mask.png" for v in ("front", "back")]
    from_files = fit_example(inputs, inputs / "front.png", inputs / "back.png", front_mask=masks[0], back_mask=masks[1], inpaint="none")
    arrays = [np.asarray(Image.open(m).convert("L")) for m in masks]
    from_arrays = fit_example(inputs, inputs / "front.png", inputs / "back.png", front_mask=arrays[0], back_mask=arrays[1], inpaint="none")
    assert np.array_equal(from_files.texture, from_arrays.texture)
    assert from_arrays.report["masks"] == from_files.report["masks"] != ["auto", "auto"]


def test_save_writes_the_folder_the_command_line_writes(example, tmp_path):
    inputs, cli = example
    fit_example(inputs, inputs / "front.png", inputs / "back.png", inpaint="none").save(tmp_path / "out")
    for name in ("garment.glb", "garment.usdz", "pattern.dxf", "texture.png", "report.json", "report.html"):
        assert (tmp_path / "out" / name).is_file(), name


@pytest.mark.parametrize(
    "call, says",
    [
        (lambda i: cloth2tex.fit(i / "nope.jpg", i / "back.png"), "nope.jpg"),
        (lambda i: cloth2tex.fit(i / "front.png", i / "back.png", "cardigan"), "cardigan"),
        (lambda i: cloth2tex.fit(i / "front.png", i / "back.png", steps=30000), "steps"),
        (lambda i: cloth2tex.fit(i / "front.png", i / "back.png", texture_size="huge"), "texture_size"),
        (lambda i: cloth2tex.fit(i / "front.png", i / "back.png", inpaint="magic"), "magic"),
        (lambda i: cloth2tex.fit(np.zeros((8, 8, 3), np.float32), i / "back.png"), "uint8"),
        (lambda i: cloth2tex.fit(np.zeros((8, 8, 2), np.uint8), i / "back.png"), "array"),
    ],
)
def test_bad_input_raises_input_error_naming_it(example, call, says):
    inputs, _ = example
    with pytest.raises(cloth2tex.InputError, match=says) as raised:
        call(inputs)
    assert isinstance(raised.value, ValueError) and "\n" not in str(raised.value)


def test_an_unwritable_folder_raises_output_error(example, tmp_path):
    inputs, _ = example
    garment = fit_example(inputs, inputs / "front.png", inputs / "back.png", inpaint="none", steps=0)
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(cloth2tex.OutputError) as raised:
        garment.save(blocker / "out")
    assert isinstance(raised.value, OSError)


def test_the_gil_is_released_while_fitting(example):
    inputs, _ = example
    done = threading.Event()
    worker = threading.Thread(target=lambda: (fit_example(inputs, inputs / "front.png", inputs / "back.png", inpaint="none"), done.set()))
    start = time.perf_counter()
    worker.start()
    spins = 0
    while not done.is_set():
        spins += 1
    worker.join()
    seconds = time.perf_counter() - start
    # Held, the GIL would stop this loop for the whole fit.
    assert spins > 1000 * seconds, f"{spins} turns in {seconds:.2f} s"


def test_templates_lists_the_built_in_ones():
    names = cloth2tex.templates()
    assert "tshirt" in names and "trousers" in names


def test_the_manifest_example_fits_every_item_with_two_processes(example, tmp_path):
    inputs, _ = example
    manifest = tmp_path / "items.csv"
    rows = ["id,front,back,category,front_mask,back_mask"] + [f"item-{i},{inputs}/front.png,{inputs}/back.png,tshirt,," for i in range(2)]
    manifest.write_text("\n".join(rows) + "\n")
    script = Path(__file__).resolve().parents[1] / "examples" / "fit_manifest.py"
    run = subprocess.run([sys.executable, script, manifest, tmp_path / "out", "2"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert sorted(line.split(":")[0] for line in run.stdout.splitlines()) == ["item-0", "item-1"], run.stdout
    assert all((tmp_path / "out" / f"item-{i}" / "report.json").is_file() for i in range(2))


def test_the_ray_example_fits_a_manifest_on_a_local_two_worker_cluster(example, tmp_path):
    pytest.importorskip("ray.data", reason="SKIPPED: Ray is not installed (pip install 'ray[data]')")
    inputs, _ = example
    manifest = tmp_path / "items.csv"
    manifest.write_text("id,front,back,category\n" + "".join(f"item-{i},{inputs}/front.png,{inputs}/back.png,tshirt\n" for i in range(2)))
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    # A cluster of its own on the loopback address, with a token of its own.
    token = tmp_path / "ray_token"
    token.write_text(secrets.token_hex(32))
    env = dict(os.environ, RAY_AUTH_TOKEN_PATH=str(token))
    ray_cli = Path(sys.executable).parent / "ray"
    start = [ray_cli, "start", "--head", "--num-cpus=2", "--node-ip-address=127.0.0.1", f"--port={port}", "--include-dashboard=false", "--disable-usage-stats"]
    started = subprocess.run(start, capture_output=True, text=True, env=env)
    assert started.returncode == 0, started.stderr
    try:
        script = Path(__file__).resolve().parents[1] / "examples" / "fit_with_ray.py"
        run = subprocess.run([sys.executable, script, manifest, tmp_path / "out", f"127.0.0.1:{port}"], capture_output=True, text=True, env=env, timeout=600)
    finally:
        subprocess.run([ray_cli, "stop", "--force"], capture_output=True, env=env)
    assert run.returncode == 0, run.stderr[-2000:]
    lines = sorted(line for line in run.stdout.splitlines() if line.startswith("item-"))
    assert [line.split(":")[0] for line in lines] == ["item-0", "item-1"] and all("IoU" in line for line in lines), run.stdout
    assert all((tmp_path / "out" / f"item-{i}" / "report.json").is_file() for i in range(2))


def test_ctrl_c_stops_a_fit(example):
    inputs, _ = example
    # A fit of thousands of steps, interrupted once it is under way.
    code = (
        "import sys, cloth2tex\n"
        "print('fitting', flush=True)\n"
        f"cloth2tex.fit({str(inputs / 'front.png')!r}, {str(inputs / 'back.png')!r}, steps=20000, inpaint='none')\n"
    )
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "fitting"
    time.sleep(3)
    child.send_signal(signal.SIGINT)
    start = time.perf_counter()
    _, stderr = child.communicate(timeout=60)
    assert child.returncode != 0 and "KeyboardInterrupt" in stderr, stderr[-2000:]
    assert time.perf_counter() - start < 10, "the fit stops within a few steps"
