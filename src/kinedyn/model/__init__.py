"""Robot descriptions: joints, links, the immutable model, builders and robot files."""

from .joint import Joint, Link
from .model import RobotModel
# <peers: model transforms>
from .lock import lock
from .payload import Payload, as_payload, with_payload

__all__ = ["Joint", "Link", "RobotModel", "lock", "with_payload", "Payload", "as_payload"]
