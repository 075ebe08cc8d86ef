//! Serialisation of the results (the `serde` feature), with the keys the command line prints, so
//! that every front end prints the same: a point is `[x, y]`; a witness is `through`,
//! `through_kinds`, `side` (always `"left"`: the half-plane is left of the directed line),
//! `closed`, `area`, `count` and a `description`; a discrepancy is `n`, `discrepancy` (the double),
//! `exact` (the rational `"p/q"`) and `witness`; a search's result adds `evaluations` and `points`.

use crate::discrepancy::{Discrepancy, Witness};
use crate::exact::ExactValue;
use crate::predicates::Point;
use crate::search::Found;
use serde::ser::{SerializeMap, SerializeTuple};
use serde::{Serialize, Serializer};

impl Serialize for Point {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut t = serializer.serialize_tuple(2)?;
        t.serialize_element(&self.x)?;
        t.serialize_element(&self.y)?;
        t.end()
    }
}

impl<'de> serde::Deserialize<'de> for Point {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Point, D::Error> {
        let [x, y] = <[f64; 2]>::deserialize(deserializer)?;
        Ok(Point::new(x, y))
    }
}

impl Serialize for ExactValue {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

/// A witness together with the `n` its description needs.
struct WitnessOf<'a>(&'a Witness, u32);

impl Serialize for WitnessOf<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let WitnessOf(w, n) = self;
        let mut m = serializer.serialize_map(Some(7))?;
        m.serialize_entry("through", &w.through)?;
        m.serialize_entry("through_kinds", &w.kinds)?;
        m.serialize_entry("side", "left")?;
        m.serialize_entry("closed", &w.closed)?;
        m.serialize_entry("area", &w.area)?;
        m.serialize_entry("count", &w.count)?;
        m.serialize_entry("description", &w.description(*n))?;
        m.end()
    }
}

impl Serialize for Discrepancy {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut m = serializer.serialize_map(Some(4))?;
        m.serialize_entry("n", &self.n)?;
        m.serialize_entry("discrepancy", &self.value)?;
        m.serialize_entry("exact", &self.exact())?;
        m.serialize_entry("witness", &WitnessOf(&self.witness, self.n))?;
        m.end()
    }
}

impl Serialize for Found {
    /// `n`, `discrepancy`, `exact`, `evaluations`, `points`, `witness`.
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let d = &self.discrepancy;
        let mut m = serializer.serialize_map(Some(6))?;
        m.serialize_entry("n", &self.points.len())?;
        m.serialize_entry("discrepancy", &d.value)?;
        m.serialize_entry("exact", &d.exact())?;
        m.serialize_entry("evaluations", &self.evaluations)?;
        m.serialize_entry("points", &self.points)?;
        m.serialize_entry("witness", &WitnessOf(&d.witness, d.n))?;
        m.end()
    }
}
