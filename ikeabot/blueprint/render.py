"""blueprint.png: a headless picture of the assembly (pybullet's TinyRenderer, no GPU).

Parts are drawn in the assembly frame of poses.json, one colour per part type. The
pybullet client is opened and closed here; nothing global survives a call.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os
import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import numpy as np
from scipy.spatial.transform import Rotation

from ikeabot.kit.model import Shape
from ikeabot.preplan.model import Assembly

PALETTE = (
    (0.80, 0.62, 0.40),
    (0.36, 0.52, 0.74),
    (0.74, 0.36, 0.34),
    (0.44, 0.66, 0.42),
    (0.62, 0.46, 0.72),
    (0.88, 0.74, 0.30),
    (0.40, 0.70, 0.72),
    (0.60, 0.60, 0.60),
)
VIEW_DIRECTION = (1.0, -0.6, 0.8)
FIELD_OF_VIEW = 40.0  # degrees


def _pybullet() -> ModuleType:
    """Import pybullet without the build banner it prints on standard error."""
    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 2)
            import pybullet

            ctypes.CDLL(None).fflush(None)
    finally:
        os.dup2(saved, 2)
        os.close(saved)
    return pybullet


@contextlib.contextmanager
def _client() -> Iterator[tuple[ModuleType, int]]:
    pb = _pybullet()
    client = pb.connect(pb.DIRECT)
    try:
        yield pb, client
    finally:
        pb.disconnect(client)


def _visual(pb: ModuleType, client: int, shape: Shape, rgba: list[float]) -> int:
    if shape.kind == "box":
        return pb.createVisualShape(
            pb.GEOM_BOX,
            halfExtents=list(shape.half_extents),
            rgbaColor=rgba,
            physicsClientId=client,
        )
    if shape.kind == "cylinder":
        return pb.createVisualShape(
            pb.GEOM_CYLINDER,
            radius=shape.radius,
            length=shape.height,
            rgbaColor=rgba,
            physicsClientId=client,
        )
    if shape.kind == "sphere":
        return pb.createVisualShape(
            pb.GEOM_SPHERE, radius=shape.radius, rgbaColor=rgba, physicsClientId=client
        )
    return pb.createVisualShape(
        pb.GEOM_MESH,
        vertices=np.asarray(shape.vertices).tolist(),
        indices=np.asarray(shape.faces).ravel().tolist(),
        rgbaColor=rgba,
        physicsClientId=client,
    )


def render_assembly(assembly: Assembly, path: Path, width: int = 800, height: int = 600) -> None:
    """Draw `assembly` and save it as a PNG at `path`."""
    import imageio.v3 as iio

    kit = assembly.kit
    corners: list[np.ndarray] = []
    with _client() as (pb, client):
        for placed in assembly.parts:
            part = kit.part(placed.type)
            rgba = [*PALETTE[kit.parts.index(part) % len(PALETTE)], 1.0]
            for shape in part.shapes:
                pose = placed.transform @ shape.transform
                quat = Rotation.from_matrix(pose[:3, :3]).as_quat()
                visual = _visual(pb, client, shape, rgba)
                pb.createMultiBody(
                    baseMass=0,
                    baseVisualShapeIndex=visual,
                    basePosition=pose[:3, 3].tolist(),
                    baseOrientation=quat.tolist(),
                    physicsClientId=client,
                )
            bounds = part.bounds()
            box = np.array(
                [[x, y, z] for x in bounds[:, 0] for y in bounds[:, 1] for z in bounds[:, 2]]
            )
            corners.append(box @ placed.transform[:3, :3].T + placed.transform[:3, 3])
        points = np.concatenate(corners)
        center = (points.min(axis=0) + points.max(axis=0)) / 2
        radius = max(float(np.linalg.norm(points - center, axis=1).max()), 1e-3)
        distance = 1.0 * radius / math.sin(math.radians(FIELD_OF_VIEW / 2))
        direction = np.asarray(VIEW_DIRECTION)
        eye = center + direction / np.linalg.norm(direction) * distance
        view = pb.computeViewMatrix(
            eye.tolist(), center.tolist(), [0, 0, 1], physicsClientId=client
        )
        projection = pb.computeProjectionMatrixFOV(
            FIELD_OF_VIEW, width / height, distance / 100, distance * 3, physicsClientId=client
        )
        _w, _h, rgba_image, _depth, _seg = pb.getCameraImage(
            width,
            height,
            view,
            projection,
            renderer=pb.ER_TINY_RENDERER,
            lightDirection=[0.6, -0.4, 1.0],
            shadow=0,
            physicsClientId=client,
        )
    image = np.asarray(rgba_image, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]
    iio.imwrite(path, image)
