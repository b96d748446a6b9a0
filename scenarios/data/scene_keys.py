"""Shared by the keyframe writers (cup_keyframe.py, tunnel_keyframes.py): a scene's model
without its keyframe block (so a stale keyframe of another size cannot fail the load), and the
block replaced by a new one."""
from __future__ import annotations

import pathlib
import re

import mujoco

BLOCK = re.compile(r"  <keyframe>.*?</keyframe>\n|KEYFRAMES\n", re.S)


def model_without_keyframes(scene: pathlib.Path) -> mujoco.MjModel:
    """The model of `scene` with its `<keyframe>` block (or KEYFRAMES placeholder) removed."""
    bare = scene.with_name(f"_{scene.stem}_nokeys.xml")
    bare.write_text(BLOCK.sub("", scene.read_text()))
    try:
        return mujoco.MjModel.from_xml_path(str(bare))
    finally:
        bare.unlink()


def write_keyframes(scene: pathlib.Path, block: str) -> None:
    """Replaces the keyframe block (or KEYFRAMES placeholder) of `scene` by `block`."""
    scene.write_text(BLOCK.sub(lambda _: block, scene.read_text(), count=1))
