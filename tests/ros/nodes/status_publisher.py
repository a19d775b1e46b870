"""Publishes cssr_system/Status on /overtAttention/mode at 10 Hz: seeking, then value 2."""

import rospy
from cssr_system.msg import Status

rospy.init_node("status_publisher")
pub = rospy.Publisher("/overtAttention/mode", Status, queue_size=10)
rate = rospy.Rate(10)
while not rospy.is_shutdown():
    pub.publish(Status(state="seeking", value=2))
    rate.sleep()
