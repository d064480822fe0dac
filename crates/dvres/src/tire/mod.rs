//! Tire models: Magic Formula PAC2002 from `.tir` files, brush, linear, Burckhardt.
