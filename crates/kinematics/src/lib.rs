//! wrenchwalk-kinematics (being written).
