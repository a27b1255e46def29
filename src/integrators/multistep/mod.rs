//! Multistep methods: DHPCG (Hamming), ABM4, DIFSUB (Gear) and DE/STEP (Shampine-Gordon).

pub mod abm4;
pub mod gear;
pub mod hamming;
pub mod shampine_gordon;
