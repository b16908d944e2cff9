"""What a camera at the window really measures (thesis Chapter 6).

- :mod:`.errors`  the error theory (6.1)-(6.36): biased sampling, the tracking window, pixel
  quantisation, undetected collisions, strip statistics and the combined error; core
  dependencies only.
- :mod:`.profile` the flow a camera looks at: a Solution (or a written one) as SI profiles.
- :mod:`.camera`  the frame-rate trade-off (``granulex camera-window``) and the virtual
  camera on a Solution (``granulex measure``).
- :mod:`.synth`   synthetic image sequences with known truth (``granulex synth``).
- :mod:`.track`   the §6.1 sphere-tracking algorithm (``granulex track``).
- :mod:`.validate` detections and strip statistics against the truth of a synthetic sequence.

``synth`` and ``track`` need the optional extra: ``pip install "granulex[measure]"``
(scikit-image, trackpy). docs/measurement.md describes the whole and its validation.
"""
