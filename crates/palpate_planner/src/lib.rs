//! Hierarchical PRM with A* and the information-gain cost of Zito et al. (Sections IV-B, IV-C).
