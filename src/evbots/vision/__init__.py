"""The vision pipeline (docs/vision.md; dissertation 4.2-4.4): a synthetic robot-eye camera,
images to range data by eq 4.1, calibration of K, sim-versus-camera fidelity, and
controllers driven from image streams.

* :mod:`evbots.vision.camera` — render the 120 × 160 image an observer sees (+ noise).
* :mod:`evbots.vision.decode` — classify, split at the horizon, Σp per column,
  ``d = K·H/Σp``, occlusion → the simulator's ``rays`` and 150 ``inputs``.
* :mod:`evbots.vision.calibrate` — fit K from rendered scenes at known distances.
* :mod:`evbots.vision.fidelity` — camera versus simulator over random scenes (4.4).
* :mod:`evbots.vision.drive` — run a controller on a stream of images (the carry-over
  point to a real robot).
"""

from evbots.vision.camera import DEFAULT_CAMERA, CameraModel, CameraNoise, render
from evbots.vision.decode import DecodeResult, VisionError, decode_image, load_image

__all__ = [
    "CameraModel", "CameraNoise", "DEFAULT_CAMERA", "DecodeResult", "VisionError", "decode_image",
    "load_image", "render",
]
