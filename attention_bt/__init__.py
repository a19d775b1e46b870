"""ROS-free core of the attention controller: geometry, saliency, memory, motion, behaviours."""
