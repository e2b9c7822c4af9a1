//! wrenchwalk: walking patterns for biped robots on uneven terrain (placeholder facade; filled
//! in as the crates land).

pub mod plot;
