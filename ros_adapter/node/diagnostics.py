"""Verbose mode: diagnostic images for rqt_image_view (never OpenCV windows).

Three ``sensor_msgs/Image`` topics, published a few times a second:

- ``/overtAttention/saliency``: the scanning saliency map after habituation and
  inhibition of return, scaled up and false-coloured;
- ``/overtAttention/memory``: where memory acts (white) and what is outside the
  scanning range (grey);
- ``/overtAttention/annotated``: the camera frame with the faces (green, mutual gaze
  thicker), the last scanning winner (red cross) and the gaze target (yellow).

The drawing functions are pure and tested without ROS.
"""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from attention_bt.blackboard import Diagnostics, GazeGoal
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import CameraSpec, base_to_head, head_to_pixel
from attention_bt.model.percepts import CameraFrame, FaceFrame

Rgb = npt.NDArray[np.uint8]


def colour_map(values: npt.NDArray[np.float32], size: tuple[int, int]) -> Rgb:
    """A [0, 1] map as an RGB image of ``size`` (width, height), false-coloured."""
    top = float(values.max()) if values.size else 0.0
    scaled = np.clip(values / top if top > 0 else values, 0.0, 1.0)
    grey = (scaled * 255.0).astype(np.uint8)
    big = cv2.resize(grey, size, interpolation=cv2.INTER_NEAREST)
    bgr = cv2.applyColorMap(big, cv2.COLORMAP_JET)
    return np.ascontiguousarray(bgr[:, :, ::-1])


def grey_map(values: npt.NDArray[np.float32], size: tuple[int, int]) -> Rgb:
    grey = (np.clip(values, 0.0, 1.0) * 255.0).astype(np.uint8)
    big = cv2.resize(grey, size, interpolation=cv2.INTER_NEAREST)
    return np.ascontiguousarray(np.repeat(big[:, :, None], 3, axis=2))


def annotate(
    frame: CameraFrame,
    camera: CameraSpec,
    faces: FaceFrame | None,
    winner_px: tuple[float, float] | None,
    goal: GazeGoal | None,
) -> Rgb:
    """The frame (as RGB) with faces, the scanning winner and the gaze target drawn."""
    pixels = frame.pixels
    rgb = np.repeat(pixels[:, :, None], 3, axis=2) if pixels.ndim == 2 else pixels.copy()
    rgb = np.ascontiguousarray(rgb)
    if faces is not None:
        for face in faces.faces:
            centre = (int(face.x), int(face.y))
            cv2.circle(rgb, centre, 24, (0, 255, 0), 4 if face.mutual_gaze else 2)
            cv2.putText(
                rgb,
                str(face.index),
                (centre[0] + 26, centre[1]),
                cv2.FONT_HERSHEY_SIMPLEX,
                0.6,
                (0, 255, 0),
                2,
            )
    if winner_px is not None:
        x, y = int(winner_px[0]), int(winner_px[1])
        cv2.drawMarker(rgb, (x, y), (255, 0, 0), cv2.MARKER_CROSS, 30, 3)
    if goal is not None and frame.head is not None:
        dyaw, dpitch = base_to_head(goal.angles, frame.head)
        gx, gy = head_to_pixel(dyaw, dpitch, camera)
        if 0 <= gx < rgb.shape[1] and 0 <= gy < rgb.shape[0]:
            cv2.drawMarker(rgb, (int(gx), int(gy)), (255, 255, 0), cv2.MARKER_SQUARE, 24, 2)
    return rgb


class DiagnosticPublisher:
    """Publishes the diagnostic images from the blackboard (call on the tick thread)."""

    def __init__(self, config: AttentionConfig) -> None:
        import rospy
        from sensor_msgs.msg import Image

        self.camera = config.camera_spec()
        self.size = (config.image_width // 2, config.image_height // 2)
        self._pubs = {
            name: rospy.Publisher(f"/overtAttention/{name}", Image, queue_size=1)
            for name in ("saliency", "memory", "annotated")
        }

    def _bb(self, name: str) -> Any:
        import py_trees

        from attention_bt.blackboard import DEFAULT_NAMESPACE, key

        try:
            return py_trees.blackboard.Blackboard.get(key(DEFAULT_NAMESPACE, name))
        except KeyError:
            return None

    def publish(self) -> None:
        from ros_adapter.conversions import image_to_msg

        diag: Diagnostics | None = self._bb("diagnostics")
        image: CameraFrame | None = self._bb("image")
        if diag is not None and diag.saliency is not None:
            self._pubs["saliency"].publish(image_to_msg(colour_map(diag.saliency, self.size)))
        if diag is not None and diag.mask is not None:
            self._pubs["memory"].publish(image_to_msg(grey_map(diag.mask, self.size)))
        if image is not None:
            winner = diag.winner_px if diag is not None else None
            drawn = annotate(image, self.camera, self._bb("faces"), winner, self._bb("goal"))
            self._pubs["annotated"].publish(image_to_msg(drawn, stamp=image.stamp))
