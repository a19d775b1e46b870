"""Publishes known faces, joints, pose, sound and a camera frame under one prefix.

Topics: PREFIX/faces, PREFIX/sound, PREFIX/joints, PREFIX/pose, PREFIX/image, at 20 Hz
until stopped. ``--sound-type Float64`` and ``--legacy-faces`` publish the older test
driver's types; ``--faulty`` publishes the malformed inputs the original crashed on.
The values are module constants, so a test imports them instead of repeating them.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

FACE_LABELS = ["7", "9"]
FACE_POINTS = [(100.0, 200.0, 1.5), (500.0, 100.0, 0.0)]
FACE_GAZE = [True, False]
JOINT_NAMES = ["LShoulderPitch", "HeadPitch", "KneePitch", "HeadYaw"]
JOINT_POSITIONS = [1.0, -0.1, 0.0, 0.3]
POSE = (1.0, 2.0, 90.0)  # x, y metres, theta DEGREES
SOUND_DEGREES = 30.0
IMAGE_WIDTH, IMAGE_HEIGHT, IMAGE_PAD = 640, 480, 8


def rgb_frame() -> np.ndarray:
    """The frame's pixels in rgb order: (row % 256, col % 256, (row + col) % 256)."""
    rows, cols = np.mgrid[0:IMAGE_HEIGHT, 0:IMAGE_WIDTH]
    return np.stack([rows % 256, cols % 256, (rows + cols) % 256], axis=-1).astype(np.uint8)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--prefix", required=True)
    parser.add_argument("--sound-type", choices=("Float32", "Float64"), default="Float32")
    parser.add_argument("--legacy-faces", action="store_true")
    parser.add_argument("--faulty", action="store_true")
    parser.add_argument("--rate", type=float, default=20.0)
    args = parser.parse_args()

    import rospy
    from cssr_system.msg import face_detection_msg_file
    from geometry_msgs.msg import Point, Pose2D
    from sensor_msgs.msg import Image, JointState
    from std_msgs.msg import Float32, Float64

    from ros_adapter.conversions import legacy_face_class

    rospy.init_node("adapter_publisher", anonymous=True)
    p = args.prefix
    points = [Point(*xyz) for xyz in FACE_POINTS]
    if args.legacy_faces:
        face_type = legacy_face_class()
        faces = face_type(
            face_labels=[int(n) for n in FACE_LABELS], centroids=points, mutualGaze=FACE_GAZE
        )
    else:
        face_type = face_detection_msg_file
        faces = face_type(
            face_label_id=FACE_LABELS,
            centroids=points,
            width=[30.0, 40.0],
            height=[30.0, 40.0],
            mutualGaze=FACE_GAZE,
        )
    sound_type = Float64 if args.sound_type == "Float64" else Float32
    sound = sound_type(data=SOUND_DEGREES)
    joints = JointState(name=JOINT_NAMES, position=JOINT_POSITIONS)
    if args.faulty:
        # an empty mutualGaze, a NaN and a negative pixel; NaN sound; no HeadPitch
        faces = face_detection_msg_file(
            face_label_id=["good", "nan", "negative"],
            centroids=[
                Point(320.0, 240.0, math.nan),
                Point(math.nan, 1.0, 1.0),
                Point(-5.0, 10.0, 1.0),
            ],
        )
        sound = sound_type(data=math.nan)
        joints = JointState(name=["HeadYaw"], position=[0.2])

    rows = rgb_frame()[:, :, ::-1].reshape(IMAGE_HEIGHT, IMAGE_WIDTH * 3)  # bgr
    padded = np.concatenate([rows, np.zeros((IMAGE_HEIGHT, IMAGE_PAD), np.uint8)], axis=1)
    image = Image(
        height=IMAGE_HEIGHT,
        width=IMAGE_WIDTH,
        encoding="bgr8",
        step=IMAGE_WIDTH * 3 + IMAGE_PAD,
        data=padded.tobytes(),
    )

    pubs = [
        (rospy.Publisher(f"{p}/joints", JointState, queue_size=10), joints),
        (rospy.Publisher(f"{p}/faces", face_type, queue_size=10), faces),
        (rospy.Publisher(f"{p}/sound", sound_type, queue_size=10), sound),
        (rospy.Publisher(f"{p}/pose", Pose2D, queue_size=10), Pose2D(*POSE)),
        (rospy.Publisher(f"{p}/image", Image, queue_size=1), image),
    ]
    print("ready", flush=True)
    rate = rospy.Rate(args.rate)
    while not rospy.is_shutdown():
        for pub, msg in pubs:
            pub.publish(msg)
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break


if __name__ == "__main__":
    main()
