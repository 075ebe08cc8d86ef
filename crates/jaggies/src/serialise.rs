//! Serialisation of the results (the `serde` feature), with the keys the command line prints, so
//! that every front end prints the same: a point is `[x, y]`; a witness is `through`,
//! `through_kinds`, `side` (always `"left"`: the half-plane is left of the directed line),
//! `closed`, `area`, `count` and a `description`; a discrepancy is `n`, `discrepancy` (the double),
//! `exact` (the rational `"p/q"`) and `witness`; a search's result adds `measure`, `evaluations` and
//! `points`. Other measures add `measure`; the star's witness box is `corner`, `closed`, `area`,
//! `count`, `description`; a smooth measure says whether it is `squared`.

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
    /// `n`, `measure`, `discrepancy` (the measure's value), `evaluations`, `points`, and what the
    /// measure has: `exact` and `witness` (half-plane, star), `squared` (the smooth ones); for a
    /// measure other than `halfplane`, `halfplane` is the set's exact half-plane discrepancy.
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use crate::measures::Measured;
        let d = &self.discrepancy;
        let mut m = serializer.serialize_map(None)?;
        m.serialize_entry("n", &self.points.len())?;
        m.serialize_entry("measure", &self.measured.measure())?;
        m.serialize_entry("discrepancy", &self.measured.value())?;
        m.serialize_entry("evaluations", &self.evaluations)?;
        m.serialize_entry("points", &self.points)?;
        match &self.measured {
            Measured::HalfPlane(_) => {
                m.serialize_entry("exact", &d.exact())?;
                m.serialize_entry("witness", &WitnessOf(&d.witness, d.n))?;
            }
            Measured::Star(star) => {
                m.serialize_entry("exact", &star.exact())?;
                m.serialize_entry("witness", &StarBox(star))?;
                m.serialize_entry("halfplane", &d.value)?;
            }
            Measured::Smooth { measure, .. } => {
                m.serialize_entry("squared", &measure.squared())?;
                m.serialize_entry("halfplane", &d.value)?;
            }
        }
        m.end()
    }
}

/// A star witness box: `corner`, `closed`, `area`, `count`, `description`.
struct StarBox<'a>(&'a crate::measures::StarDiscrepancy);

impl Serialize for StarBox<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let (w, n) = (&self.0.witness, self.0.n);
        let mut m = serializer.serialize_map(Some(5))?;
        m.serialize_entry("corner", &w.corner)?;
        m.serialize_entry("closed", &w.closed)?;
        m.serialize_entry("area", &w.area)?;
        m.serialize_entry("count", &w.count)?;
        m.serialize_entry("description", &self.0.description_of_witness(n))?;
        m.end()
    }
}

impl Serialize for crate::measures::StarDiscrepancy {
    /// `n`, `discrepancy`, `exact`, `measure` (`"star"`) and the witness box: `corner`, `closed`,
    /// `area`, `count`, `description`.
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut m = serializer.serialize_map(Some(5))?;
        m.serialize_entry("n", &self.n)?;
        m.serialize_entry("discrepancy", &self.value)?;
        m.serialize_entry("exact", &self.exact())?;
        m.serialize_entry("measure", "star")?;
        m.serialize_entry("witness", &StarBox(self))?;
        m.end()
    }
}

impl Serialize for crate::measures::Measured {
    /// A half-plane or star result as above, with `measure`; a smooth measure's `n`,
    /// `discrepancy`, `measure` and `squared` (whether the value is a square, as scipy returns it).
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use crate::measures::Measured;
        match self {
            Measured::HalfPlane(d) => {
                let mut m = serializer.serialize_map(Some(5))?;
                m.serialize_entry("n", &d.n)?;
                m.serialize_entry("discrepancy", &d.value)?;
                m.serialize_entry("exact", &d.exact())?;
                m.serialize_entry("measure", "halfplane")?;
                m.serialize_entry("witness", &WitnessOf(&d.witness, d.n))?;
                m.end()
            }
            Measured::Star(s) => s.serialize(serializer),
            Measured::Smooth { measure, value, n } => {
                let mut m = serializer.serialize_map(Some(4))?;
                m.serialize_entry("n", n)?;
                m.serialize_entry("discrepancy", value)?;
                m.serialize_entry("measure", measure)?;
                m.serialize_entry("squared", &measure.squared())?;
                m.end()
            }
        }
    }
}
