//! The extended Hill-type muscle model (EHTM, LS-DYNA user material 41), `ehtm_mat156.md`
//! Part B. Under construction.
