//! The VEXAT muscle model (LS-DYNA user material 43), `vexat.md`. Under construction.
