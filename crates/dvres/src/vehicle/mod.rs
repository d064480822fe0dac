//! Vehicles: parameters, the multi-axle full-vehicle model, the single-track model, classes.
