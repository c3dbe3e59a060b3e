"""The twitch routine's learning from its recordings: twitches that did not move their servo."""

import numpy as np
import pytest

from modkit.controller import ControllerError, TwitchProtocol
from modkit.controller.probing import STILL_FRAMES, TwitchRecording, TwitchRoutine

N_MOTORS, N_CELLS = 2, 2


def recording(protocol, motor, direction, moves=True):
    """A twitch of ``motor``: still, then the ramp read back (or, if it does not move, one
    position quantum the other way, as a loaded servo that sags does), with load-cell forces
    following the motor's angle by a fixed slope."""
    n = STILL_FRAMES + protocol.ramp_samples
    positions = np.zeros((n, N_MOTORS))
    ramp = protocol.ramp(direction) if moves else np.full(protocol.ramp_samples, -direction * 0.005)
    positions[STILL_FRAMES:, motor] = ramp
    forces = np.zeros((n, N_CELLS, 3))
    forces[:, motor, 2] = 10.0 * positions[:, motor]  # own cell's z, 10 N/rad
    forces[:, 1 - motor, 2] = -4.0 * positions[:, motor]
    return TwitchRecording(motor, direction, protocol.dt * np.arange(n), positions, forces,
                           np.zeros((n, 3)), np.zeros((n, 3)))


def routine_with(moves):
    protocol = TwitchProtocol()
    routine = TwitchRoutine(protocol, N_MOTORS)
    routine.recordings = [recording(protocol, m, d, moves(m, d)) for m, d in protocol.schedule(N_MOTORS)]
    return routine


def test_twitches_that_did_not_move_are_left_out_and_their_direction_learned_from_the_other():
    learning = routine_with(lambda m, d: not (m == 1 and d == -1)).learn()
    assert learning.one_way == ((1, -1),)
    assert len(learning.unmoved) == TwitchProtocol().cycles
    assert all(m == 1 and d == -1 and net > 0 for m, d, net in learning.unmoved)
    jac = learning.jacobian
    np.testing.assert_array_equal(jac.w_negative[:, 1], jac.w_positive[:, 1])
    z = [2, 5]  # each cell's z row (x, y, z per cell)
    # motor 1 loads cell 1 at 10 N/rad and unloads cell 0 at 4: the slopes come out as made
    assert jac.jacobian[z, 1] == pytest.approx([-4.0, 10.0], rel=0.05)
    assert jac.jacobian[z, 0] == pytest.approx([10.0, -4.0], rel=0.05)
    assert all(not (r.motor == 1 and r.direction == -1) for r in learning.records)


def test_every_twitch_moving_learns_both_directions():
    learning = routine_with(lambda m, d: True).learn()
    assert learning.one_way == () and learning.unmoved == ()


def test_a_servo_that_moved_neither_way_is_an_error():
    with pytest.raises(ControllerError, match="either direction") as info:
        routine_with(lambda m, d: m != 0).learn()
    assert info.value.value == [0]
