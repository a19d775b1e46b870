"""The rospy side: node, service, subscribers, action client, watcher, simulator."""
