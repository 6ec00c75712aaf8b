//! A 6-D particle belief over the object pose: initial fit from a point cloud, contact/no-contact updates, hypotheses.
