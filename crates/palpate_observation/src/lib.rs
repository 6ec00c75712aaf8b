//! The contact observation model of Zito et al. (Section IV-A) and the information-gain factor J of eq. (7).
