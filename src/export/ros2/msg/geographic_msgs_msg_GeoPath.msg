std_msgs/Header header
geographic_msgs/GeoPoseStamped[] poses
