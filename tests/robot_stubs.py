"""A robot that implements the interface and does nothing, for tests of what the base class gives every backend."""

from singingbot.robot_interface import Robot


class NullRobot(Robot):
    """Connects to nothing, sends every command back, observes nothing."""

    is_connected = False

    def connect(self) -> None:
        pass

    def send_action(self, command):
        return command

    def get_observation(self) -> dict:
        return {}

    def disconnect(self) -> None:
        pass
