//! wrenchwalk-terrain (being written).
