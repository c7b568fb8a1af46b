"""Echo node: the cost of ROS 2 alone, the baseline of ``bench/latency.py``.

It has the interface of ``inflation_node`` and nothing else: it subscribes
``forebody/twist`` (geometry_msgs/TwistStamped, sensor-data QoS) and answers each message
with the same four outputs on the same topics with the same QoS -- ``canopy/radius`` and
``lines/tension`` (std_msgs/Float64), ``canopy/drag`` (geometry_msgs/Vector3Stamped) and
``forebody/riser_force`` (geometry_msgs/WrenchStamped), the last published last -- the
stamped ones carrying the input's header. There is no model: the radius and tension are 0,
the drag and riser force are the input velocity. The four messages are allocated once and
reused, as the inflation node does.

Run: ``python bench/echo_node.py`` (ROS arguments accepted); stops on SIGINT or SIGTERM and
then prints the number of inputs it received (the driver's count of inputs lost on the way in).
"""

import sys

import rclpy
from geometry_msgs.msg import TwistStamped, Vector3Stamped, WrenchStamped
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from std_msgs.msg import Float64

#: The inflation node's output QoS: reliable, keep last 10, volatile.
OUTPUT_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)


class EchoNode(Node):
    """Answer each forebody/twist message with the four outputs of inflation_node."""

    def __init__(self):
        """Create the four publishers, the reused messages and the subscription."""
        super().__init__('echo_node')
        self._pub_radius = self.create_publisher(Float64, 'canopy/radius', OUTPUT_QOS)
        self._pub_tension = self.create_publisher(Float64, 'lines/tension', OUTPUT_QOS)
        self._pub_drag = self.create_publisher(Vector3Stamped, 'canopy/drag', OUTPUT_QOS)
        self._pub_riser = self.create_publisher(WrenchStamped, 'forebody/riser_force',
                                                OUTPUT_QOS)
        self._radius = Float64()
        self._tension = Float64()
        self._drag = Vector3Stamped()
        self._riser = WrenchStamped()
        self.received = 0
        self.create_subscription(TwistStamped, 'forebody/twist', self.on_twist,
                                 qos_profile_sensor_data)

    def on_twist(self, msg):
        """Publish radius, tension, drag and riser force (last) for one input."""
        self.received += 1
        v = msg.twist.linear
        self._pub_radius.publish(self._radius)
        self._pub_tension.publish(self._tension)
        m = self._drag
        m.header = msg.header
        m.vector.x, m.vector.y, m.vector.z = v.x, v.y, v.z
        self._pub_drag.publish(m)
        m = self._riser
        m.header = msg.header
        f = m.wrench.force
        f.x, f.y, f.z = v.x, v.y, v.z
        self._pub_riser.publish(m)


def main(args=None):
    """Spin the echo node on a SingleThreadedExecutor until SIGINT or SIGTERM."""
    node = None
    try:
        rclpy.init(args=args)
        node = EchoNode()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            print(f'echo_node: received {node.received}', flush=True)
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
