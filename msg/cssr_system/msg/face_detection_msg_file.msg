string[] face_label_id
geometry_msgs/Point[] centroids
float32[] width
float32[] height
bool[] mutualGaze
