std_msgs/Header header
geographic_msgs/GeoPose pose
