"""modkit's side of the AX-12A bus, on ``dynamixel-sdk``'s Protocol 1.0 packet handler.

:class:`ServoBus` takes a port: ``dynamixel_sdk.PortHandler`` on a real serial device
(:meth:`ServoBus.open`), or any object with its methods (``emulator.EmulatedPort``). It
pings, reads a servo's state, writes every servo's goal at once and sets compliance and
torque. An AX-12A has no bulk read (the SDK's ``GroupSyncRead`` does nothing on Protocol 1.0
and Bulk Read is MX/X only), so the state is read servo by servo, as the paper's firmware
does, in one READ_DATA a servo of addresses 36-46 (present position, speed, load, voltage,
temperature, registered, moving); goals go out in one SYNC_WRITE, which no servo answers.

Every SDK result other than success and every error bit of a status packet becomes one
:class:`BusError` with the servo's ID, what was asked and what came back.
``dynamixel-sdk`` is imported here only, and only when a packet handler is needed: it is the
optional extra ``robot``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from modkit.controller.servo import ComplianceSetting

from . import ax12a as table
from .errors import BackendMissing, BusError, UnitError
from .protocol import BROADCAST_ID, MAX_ID, ErrorBits

INSTALL_HINT = "install modkit's robot extra: pip install -c constraints.txt '.[robot]'"

# dynamixel_sdk.robotis_def's communication results, in words
RESULTS = {
    0: "success",
    -1000: "the port is busy: another transfer has not finished",
    -1001: "the instruction packet could not be sent",
    -1002: "no status packet could be received",
    -2000: "the instruction packet is malformed (too long)",
    -3000: "the status packet is still arriving",
    -3001: "no status packet: the servo did not answer before the timeout",
    -3002: "the status packet came back corrupted (wrong checksum or cut short)",
    -9000: "Protocol 1.0 does not offer this",
}


def sdk():
    """The ``dynamixel_sdk`` module, or a :class:`BackendMissing` with the install hint."""
    try:
        import dynamixel_sdk
    except ImportError as missing:
        raise BackendMissing("dynamixel-sdk", INSTALL_HINT) from missing
    return dynamixel_sdk


@dataclass(frozen=True)
class ServoState:
    """One servo's present values as read (raw control-table units), with their meaning as
    properties: ``angle`` (rad), ``velocity`` (rad/s), ``load`` (a signed fraction of the
    maximum torque), ``volts``; ``temperature`` is in deg C."""

    id: int
    position: int
    speed: int
    raw_load: int
    voltage: int
    temperature: int
    registered: bool
    moving: bool

    @property
    def angle(self) -> float:
        """The joint angle, rad (0 at position 512)."""
        return table.position_to_radians(self.position)

    @property
    def velocity(self) -> float:
        """The joint speed, rad/s, counter-clockwise positive."""
        return table.speed_to_radians_per_second(self.speed)

    @property
    def load(self) -> float:
        """The load, a signed fraction of the maximum torque, counter-clockwise positive."""
        return table.load_to_fraction(self.raw_load)

    @property
    def volts(self) -> float:
        """The supply voltage, V."""
        return table.voltage_to_volts(self.voltage)

    @classmethod
    def from_bytes(cls, servo_id: int, data: bytes) -> ServoState:
        """The state in the 11 bytes of addresses 36-46."""
        def at(register: table.Register) -> int:
            offset = register.address - table.STATE_FIRST
            return register.decode(data[offset:offset + register.size])
        return cls(servo_id, at(table.PRESENT_POSITION), at(table.PRESENT_SPEED), at(table.PRESENT_LOAD),
                   at(table.PRESENT_VOLTAGE), at(table.PRESENT_TEMPERATURE), bool(at(table.REGISTERED)),
                   bool(at(table.MOVING)))


def _servo_id(servo_id: int) -> int:
    if isinstance(servo_id, bool) or not (isinstance(servo_id, int) and 0 <= servo_id <= MAX_ID):
        raise UnitError("servo ID", servo_id, f"a whole number from 0 to {MAX_ID}")
    return servo_id


class ServoBus:
    """The servos on one port, through the SDK's ``Protocol1PacketHandler`` (or ``handler``,
    an object with its methods)."""

    def __init__(self, port, handler=None) -> None:
        self.port = port
        self.handler = handler if handler is not None else sdk().Protocol1PacketHandler()

    @classmethod
    def open(cls, port_name: str, baudrate: int = 1_000_000) -> ServoBus:
        """The bus on a serial device (``/dev/ttyUSB0``, ``COM3``) at ``baudrate``."""
        module = sdk()
        port = module.PortHandler(port_name)
        try:
            opened = port.openPort() and port.setBaudRate(baudrate)
        except (OSError, ValueError) as failure:  # pyserial's SerialException is an OSError
            raise BusError(None, f"open {port_name} at {baudrate} baud", -1001, str(failure)) from failure
        if not opened:
            raise BusError(None, f"open {port_name} at {baudrate} baud", -1001,
                           "the port did not open (a baud rate the SDK does not know?)")
        return cls(port)

    def close(self) -> None:
        """Close the port."""
        self.port.closePort()

    def abandon_transfer(self) -> None:
        """Give up a transfer that an interrupt (Ctrl-C, SIGTERM) cut short: the SDK marks its port
        in use for the length of a transfer and would refuse every later one as busy; what came
        back of it, unread, is thrown away."""
        self.port.is_using = False
        self.port.clearPort()

    def _check(self, servo_id: int | None, request: str, result: int, error: int = 0) -> None:
        if result != 0:
            raise BusError(servo_id, request, result, RESULTS.get(result, f"SDK result {result}"))
        if error:
            raise BusError(servo_id, request, result, "the servo reported an error", ErrorBits(error))

    def ping(self, servo_id: int) -> int:
        """PING the servo; its model number (12 for an AX-12A)."""
        model, result, error = self.handler.ping(self.port, _servo_id(servo_id))
        self._check(servo_id, "ping", result, error)
        return model

    def ping_all(self, servo_ids: Iterable[int]) -> dict[int, int]:
        """Ping every servo; the model number by ID. Every servo is tried, then one
        :class:`BusError` names those that did not answer (and the first failure's reason)."""
        found: dict[int, int] = {}
        failed: list[BusError] = []
        for servo_id in servo_ids:
            try:
                found[servo_id] = self.ping(servo_id)
            except BusError as failure:
                failed.append(failure)
        if failed:
            ids = ", ".join(str(f.servo_id) for f in failed)
            first = failed[0]
            raise BusError(first.servo_id, f"ping servos {ids} (answered: {sorted(found) or 'none'})",
                           first.result, first.result_text, first.error_bits)
        return found

    def read(self, servo_id: int, address: int, length: int) -> bytes:
        """``length`` bytes of the servo's table from ``address``."""
        request = f"read {length} bytes from address {address}"
        data, result, error = self.handler.readTxRx(self.port, _servo_id(servo_id), address, length)
        self._check(servo_id, request, result, error)
        if len(data) != length:
            raise BusError(servo_id, request, -3002, f"the status packet held {len(data)} bytes")
        return bytes(data)

    def read_register(self, servo_id: int, register: table.Register) -> int:
        """One register's value."""
        return register.decode(self.read(servo_id, register.address, register.size))

    def read_state(self, servo_id: int) -> ServoState:
        """The servo's present values, in one read of addresses 36-46."""
        return ServoState.from_bytes(servo_id, self.read(servo_id, table.STATE_FIRST, table.STATE_LENGTH))

    def read_states(self, servo_ids: Iterable[int]) -> tuple[ServoState, ...]:
        """Every servo's state, servo by servo (one READ_DATA each)."""
        return tuple(self.read_state(i) for i in servo_ids)

    def write(self, servo_id: int, address: int, data: bytes) -> None:
        """Write ``data`` from ``address``, acknowledged by the servo's status packet."""
        result, error = self.handler.writeTxRx(self.port, _servo_id(servo_id), address, len(data), list(data))
        self._check(servo_id, f"write {bytes(data).hex(' ').upper()} at address {address}", result, error)

    def write_register(self, servo_id: int, register: table.Register, value: int) -> None:
        """Write one register (refused here, before anything is sent, if it is read-only or
        ``value`` is out of its range)."""
        if not register.writable:
            raise UnitError(f"register {register.name!r} (address {register.address})", value,
                            "nothing: it is read-only")
        self.write(servo_id, register.address, register.encode(value))

    def sync_write(self, register: table.Register, values: Mapping[int, int]) -> None:
        """Write ``register`` of every servo in ``values`` in one SYNC_WRITE (no answer)."""
        if not values:
            return
        params = b"".join(bytes([_servo_id(i)]) + register.encode(v) for i, v in values.items())
        result = self.handler.syncWriteTxOnly(self.port, register.address, register.size, list(params),
                                              len(params))
        self._check(None, f"sync write {register.name} of servos {sorted(values)}", result)

    def write_goals(self, goals: Mapping[int, int]) -> None:
        """Every servo's goal position (units, 0-1023) at once, in one SYNC_WRITE."""
        self.sync_write(table.GOAL_POSITION, goals)

    def set_compliance(self, servo_id: int, setting: ComplianceSetting) -> None:
        """Margin and slope both ways (26-29, one write) and punch (48), acknowledged."""
        self.write(servo_id, table.CW_COMPLIANCE_MARGIN.address,
                   bytes([setting.margin, setting.margin, setting.slope, setting.slope]))
        self.write_register(servo_id, table.PUNCH, setting.punch)

    def set_compliances(self, settings: Mapping[int, ComplianceSetting]) -> None:
        """Every servo's compliance in two SYNC_WRITEs (26-29, then the punch)."""
        if not settings:
            return
        blocks = b"".join(bytes([_servo_id(i), s.margin, s.margin, s.slope, s.slope])
                          for i, s in settings.items())
        result = self.handler.syncWriteTxOnly(self.port, table.CW_COMPLIANCE_MARGIN.address, 4, list(blocks),
                                              len(blocks))
        self._check(None, f"sync write compliance of servos {sorted(settings)}", result)
        self.sync_write(table.PUNCH, {i: s.punch for i, s in settings.items()})

    def set_torque(self, servo_ids: Iterable[int], enabled: bool) -> None:
        """Torque on or off, servo by servo, each acknowledged."""
        for servo_id in servo_ids:
            self.write_register(servo_id, table.TORQUE_ENABLE, int(enabled))

    def release_all(self) -> None:
        """Torque off on every servo at once (a broadcast write: nobody answers, so a lost
        servo cannot stop the others being released)."""
        result = self.handler.write1ByteTxOnly(self.port, BROADCAST_ID, table.TORQUE_ENABLE.address, 0)
        self._check(None, "torque off (broadcast)", result)
