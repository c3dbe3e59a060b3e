"""The paper's sampling and filtering protocol (section III-B.1), in one place.

The robot's microcontroller reads its sensors and sets its servos at 50 Hz, and the twitch
recordings are smoothed by a causal moving average of five samples.
"""

CONTROL_PERIOD = 0.02  # s: the 50 Hz loop
FILTER_WINDOW = 5  # samples of the causal moving average
