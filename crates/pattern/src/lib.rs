//! wrenchwalk-pattern (being written).
