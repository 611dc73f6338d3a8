#!/usr/bin/python3
"""A small fake robot for tests/integration/ros_robot_test.cpp.

Publishes sensor_msgs/JointState for the given joints at --rate (in reverse order, so the source
must map names onto its model) and a geometry_msgs/WrenchStamped for the right wrist; follows
trajectory_msgs/JointTrajectory messages on --command-topic by jumping its published positions to
each trajectory's last point, and appends one JSON line per received trajectory to --log.

Signals: SIGUSR1 stops publishing (a lost sensor link; commands are still followed and logged),
SIGUSR2 resumes, SIGTERM ends the process.
"""
import argparse
import json
import signal
import threading

import rospy
from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--joints", required=True, help="comma-separated joint names")
    parser.add_argument("--positions", required=True, help="comma-separated initial positions")
    parser.add_argument("--joint-states-topic", default="/joint_states")
    parser.add_argument("--wrench-topic", required=True)
    parser.add_argument("--command-topic", required=True)
    parser.add_argument("--log", required=True, help="file receiving one JSON line per trajectory")
    parser.add_argument("--rate", type=float, default=100.0)
    parser.add_argument("--extra-joint", default="", help="a joint the robot model lacks, published too")
    parser.add_argument("--bad-every", type=int, default=0,
                        help="every Nth joint state message has one position too few (0: none)")
    args = parser.parse_args()

    names = args.joints.split(",")
    positions = dict(zip(names, (float(x) for x in args.positions.split(","))))
    if len(positions) != len(names):
        parser.error("--joints and --positions differ in length")
    lock = threading.Lock()
    publishing = threading.Event()
    publishing.set()
    done = threading.Event()
    signal.signal(signal.SIGUSR1, lambda *_: publishing.clear())
    signal.signal(signal.SIGUSR2, lambda *_: publishing.set())
    signal.signal(signal.SIGTERM, lambda *_: done.set())

    # rospy's own signal handling would swallow SIGTERM; the handlers above own the signals
    rospy.init_node("fake_robot", anonymous=True, disable_signals=True)
    joints_out = rospy.Publisher(args.joint_states_topic, JointState, queue_size=10, tcp_nodelay=True)
    wrench_out = rospy.Publisher(args.wrench_topic, WrenchStamped, queue_size=10, tcp_nodelay=True)
    log = open(args.log, "a", buffering=1)

    def on_trajectory(msg):
        last = list(msg.points[-1].positions) if msg.points else []
        with lock:
            for name, value in zip(msg.joint_names, last):
                positions[name] = value
        log.write(json.dumps({"joints": list(msg.joint_names), "points": len(msg.points), "last": last}) + "\n")

    rospy.Subscriber(args.command_topic, JointTrajectory, on_trajectory, queue_size=10, tcp_nodelay=True)

    period = 1.0 / args.rate
    count = 0
    while not done.is_set():
        if publishing.is_set():
            now = rospy.Time.now()
            js = JointState()
            js.header.stamp = now
            with lock:
                js.name = list(reversed(names))
                js.position = [positions[n] for n in js.name]
            if args.extra_joint:
                js.name.append(args.extra_joint)
                js.position.append(0.5)
            js.velocity = [0.0] * len(js.name)
            js.effort = [0.0] * len(js.name)
            count += 1
            if args.bad_every and count % args.bad_every == 0:
                js.position = js.position[:-1]
            joints_out.publish(js)
            w = WrenchStamped()
            w.header.stamp = now
            w.header.frame_id = "ft_sensor_right"
            w.wrench.force.z = -2.0
            wrench_out.publish(w)
        done.wait(period)
    log.close()


if __name__ == "__main__":
    main()
