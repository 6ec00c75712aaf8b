//! Grasp quality: Ferrari-Canny epsilon (L1) and force closure from contact points and normals.
