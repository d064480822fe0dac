//! The built-in vehicle classes (DESIGN §6): `sedan` (seed 001, Volvo S90), `suv` (seed 002
//! table 1, Honda CR-V), `bus` (12 m city bus), `truck` (loaded single-unit 6x4) and
//! `heavy_duty` (seed 003 table 3, 79 t, 8 axles, 16 tires). The JSON files live in
//! `crates/dvres/vehicles/` and are embedded at compile time; each value's source is in
//! `crates/dvres/vehicles/README.md`.

use super::{Vehicle, VehicleError, VehicleParams};

const IDS: &[&str] = &["sedan", "suv", "bus", "truck", "heavy_duty"];

/// Ids of the built-in classes, in the order reports list them.
pub fn ids() -> &'static [&'static str] {
    IDS
}

/// The JSON text of a built-in class.
pub fn builtin_json(id: &str) -> Option<&'static str> {
    match id {
        "sedan" => Some(include_str!("../../vehicles/sedan.json")),
        "suv" => Some(include_str!("../../vehicles/suv.json")),
        "bus" => Some(include_str!("../../vehicles/bus.json")),
        "truck" => Some(include_str!("../../vehicles/truck.json")),
        "heavy_duty" => Some(include_str!("../../vehicles/heavy_duty.json")),
        _ => None,
    }
}

/// Parses a vehicle JSON (the [`VehicleParams`] schema) without building it.
pub fn parse_params(json: &str) -> Result<VehicleParams, VehicleError> {
    serde_json::from_str(json).map_err(|e| VehicleError::Json(e.to_string()))
}

/// Parses and validates a vehicle JSON; `tir_text` as in [`Vehicle::from_params`].
pub fn from_json(json: &str, tir_text: Option<&str>) -> Result<Vehicle, VehicleError> {
    Vehicle::from_params(parse_params(json)?, tir_text)
}

/// A built-in class by id, `None` for an unknown id. The embedded files are checked by the
/// tests, so a known id always builds.
pub fn builtin(id: &str) -> Option<Vehicle> {
    builtin_json(id).and_then(|j| from_json(j, None).ok())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_class_parses_and_validates() {
        for id in ids() {
            let json = builtin_json(id).expect("listed id has a file");
            let v = from_json(json, None).unwrap_or_else(|e| panic!("{id}: {e}"));
            assert_eq!(v.id(), *id);
        }
        assert!(builtin("tractor").is_none());
    }
}
