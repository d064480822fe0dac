//! Drivers: closed-loop lateral control with preview and longitudinal speed control.
