"""modkit's bus end to end: dynamixel-sdk's own Protocol1PacketHandler on the emulated port,
the emulated servos and a plant behind them; every failure one BusError with its data."""

from __future__ import annotations

import pytest
from robot_plant import SERVO_IDS

from modkit.controller.servo import TWITCH_SOFT, WALKING
from modkit.robot import ax12a
from modkit.robot.bus import RESULTS, ServoBus, ServoState, sdk
from modkit.robot.emulator import CorruptByte, DropByte, EmulatedPort, Noise, control_table
from modkit.robot.errors import BusError, UnitError
from modkit.robot.protocol import ErrorBits

dynamixel_sdk = pytest.importorskip("dynamixel_sdk")


@pytest.fixture
def bus(port) -> ServoBus:
    return ServoBus(port)


def test_the_result_codes_are_the_sdks():
    d = dynamixel_sdk
    assert set(RESULTS) == {d.COMM_SUCCESS, d.COMM_PORT_BUSY, d.COMM_TX_FAIL, d.COMM_RX_FAIL, d.COMM_TX_ERROR,
                            d.COMM_RX_WAITING, d.COMM_RX_TIMEOUT, d.COMM_RX_CORRUPT, d.COMM_NOT_AVAILABLE}
    assert sdk() is dynamixel_sdk


def test_ping_all_and_read_every_state(bus, robot):
    assert bus.ping_all(SERVO_IDS) == dict.fromkeys(SERVO_IDS, ax12a.MODEL_NUMBER_AX12A)
    states = bus.read_states(SERVO_IDS)
    assert all(isinstance(s, ServoState) for s in states)
    assert [s.position for s in states] == [control_table(robot, i)["present position"] for i in SERVO_IDS]
    assert states[1].angle == pytest.approx(0.1, abs=ax12a.RADIANS_PER_UNIT / 2)
    assert states[0].volts == pytest.approx(12.0) and states[0].temperature == 35 and not states[0].moving


def test_goals_go_out_in_one_sync_write_and_the_plant_follows(bus, robot, port):
    bus.set_torque(SERVO_IDS, True)
    goals = {i: 400 + 20 * i for i in SERVO_IDS}
    before = port.packets_written
    bus.write_goals(goals)
    assert port.packets_written == before + 1
    for _ in range(30):
        robot.advance()
    states = bus.read_states(SERVO_IDS)
    assert all(abs(s.position - goals[s.id]) <= 2 for s in states)  # within the margin and rounding
    assert all(robot.plant.drives[k].torque_enabled for k in range(len(SERVO_IDS)))


def test_compliance_per_servo_and_at_once(bus, robot):
    bus.set_compliance(3, TWITCH_SOFT)
    table = control_table(robot, 3)
    assert (table["CW compliance margin"], table["CCW compliance slope"], table["punch"]) == (2, 128, 20)
    bus.set_compliances(dict.fromkeys(SERVO_IDS, WALKING))
    robot.advance()
    assert {d.compliance() for d in robot.plant.drives} == {WALKING}


def test_a_lost_servo_is_one_bus_error_naming_it_and_what_was_asked(bus, robot):
    robot.bus.silence(5)
    with pytest.raises(BusError) as caught:
        bus.read_state(5)
    error = caught.value
    assert (error.servo_id, error.result) == (5, dynamixel_sdk.COMM_RX_TIMEOUT)
    assert str(error) == ("servo 5: read 11 bytes from address 36: no status packet: the servo did not "
                          "answer before the timeout")
    with pytest.raises(BusError, match=r"ping servos 5 \(answered: \[1, 2, 3, 4, 6, 7, 8\]\)"):
        bus.ping_all(SERVO_IDS)


def test_status_error_bits_become_a_bus_error(bus, robot):
    robot.overheat(2, 80.0)
    with pytest.raises(BusError, match="servo 2: read 11 bytes .* the servo reported an error "
                                       r"\(status error bits: overheating\)") as caught:
        bus.read_state(2)
    assert caught.value.error_bits == ErrorBits.OVERHEATING
    bus.write(4, ax12a.CW_ANGLE_LIMIT.address, (400).to_bytes(2, "little"))
    with pytest.raises(BusError, match="angle limit"):
        bus.write(4, ax12a.GOAL_POSITION.address, (100).to_bytes(2, "little"))
    with pytest.raises(UnitError, match="read-only"):
        bus.write_register(1, ax12a.PRESENT_POSITION, 5)
    with pytest.raises(UnitError, match="0 to 1023"):
        bus.write_goals({1: 2000})


def test_noise_before_an_answer_is_recovered_by_the_sdk_and_a_spoiled_answer_is_an_error(bus, port):
    port.inject(Noise(b"\x13\x37\xff"))
    assert bus.read_state(1).id == 1
    port.inject(CorruptByte(6))
    with pytest.raises(BusError, match="corrupted") as caught:
        bus.read_state(1)
    assert caught.value.result == dynamixel_sdk.COMM_RX_CORRUPT
    port.inject(DropByte(8))
    with pytest.raises(BusError, match="servo 1: read 11 bytes from address 36"):
        bus.read_state(1)
    assert bus.read_state(1).id == 1  # the next exchange is clean


def test_release_all_reaches_every_servo_even_with_one_lost(bus, robot):
    bus.set_torque(SERVO_IDS, True)
    robot.bus.silence(7)
    bus.release_all()
    assert [control_table(robot, i)["torque enable"] for i in SERVO_IDS] == [0, 0, 0, 0, 0, 0, 1, 0]


def test_opening_a_port_that_does_not_exist_is_one_bus_error():
    with pytest.raises(BusError, match="open /nonexistent/tty at 1000000 baud"):
        ServoBus.open("/nonexistent/tty")


def test_the_emulated_port_has_the_sdk_ports_methods():
    sdk_methods = {n for n in vars(dynamixel_sdk.PortHandler) if not n.startswith("_")}
    ours = {n for n in dir(EmulatedPort) if not n.startswith("_")}
    assert sdk_methods - {"setupPort", "getCFlagBaud"} <= ours


def test_a_transfer_an_interrupt_cut_short_is_abandoned_and_the_next_goes_through(bus, robot, port):
    """A Ctrl-C in the middle of a transfer left the SDK's port in use: the recentring that follows
    was refused as busy (the servos were not released: the flaky
    test_a_signal_ends_the_walk_recentred_and_released)."""
    bus.set_torque(SERVO_IDS, True)
    port.is_using = True  # as a KeyboardInterrupt inside the SDK's txRxPacket leaves it
    with pytest.raises(BusError, match="the port is busy"):
        bus.release_all()
    bus.abandon_transfer()
    bus.release_all()
    assert [control_table(robot, i)["torque enable"] for i in SERVO_IDS] == [0] * len(SERVO_IDS)
