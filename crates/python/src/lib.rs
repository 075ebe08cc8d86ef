//! `jaggies._jaggies`: the Python extension of Jaggies, a thin layer over the library.
//!
//! # Design note
//!
//! *What.* The compiled half of the Python package `jaggies` (its Python half, in
//! `python/jaggies`, turns `seed`/`rng`/`progress` arguments into plain values, and holds the
//! `qmc` engines and the plot). Everything this file does is converting and reporting: numpy
//! arrays to points, the library's typed errors to Python exceptions, results to Python objects.
//! The computations are the library's, called exactly as the command line calls them, so the
//! values are the command line's, bit for bit.
//!
//! *Arrays in.* A C-contiguous `float64` `(n, 2)` array is read in place (no numpy conversion);
//! any other array-like goes through `numpy.asarray(sample, dtype=float64)` first. The points are
//! then checked as the library checks every sample set, and a bad one raises `ValueError` with the
//! library's message, prefixed by the argument's name (`sample: point 3: x = 1.5 is outside the
//! pixel [0, 1]`).
//!
//! *The GIL, Ctrl-C and progress.* Short calls (at most `INLINE_MAX_POINTS` points) run in the
//! calling thread with the GIL released. Longer ones run on a worker thread while the calling
//! thread waits with the GIL released, waking every `WATCH_INTERVAL` to run Python's signal
//! handlers (`KeyboardInterrupt` on Ctrl-C) and to pass the units done since the last wake to the
//! `progress` callable. Either of them raising sets the flag the library's [`Progress`] reads, the
//! library stops within one unit of work (a centre's sweep, a candidate), and the exception is
//! raised once the worker has returned. So another Python thread runs while one computes, and
//! Ctrl-C stops a long computation within a fraction of a second.
//!
//! *Panics.* A panic in the library (a bug: the library has none by design) is caught at this
//! boundary and raised as `jaggies.InternalError`, never unwinding into the interpreter.
//!
//! *Complexity.* The library's; the layer adds one copy of the points (`O(n)`) and, for watched
//! calls, one thread start (tens of microseconds).
#![forbid(unsafe_code)]

use jaggies::discrepancy::{discrepancy_with, Algorithm, Options};
use jaggies::measures::{Measure, Measured, StarDiscrepancy};
use jaggies::sampling::{generate, layout, Kind};
use jaggies::search::{candidate_seed, BestOf, Found, Optimize};
use jaggies::{Discrepancy, Error, Point, Progress, SampleSet};
use numpy::{PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

pyo3::create_exception!(
    jaggies,
    InternalError,
    PyRuntimeError,
    "A bug in Jaggies (an internal error, such as a panic of the Rust library): please report it."
);

/// Calls on at most this many points run in the calling thread (a few milliseconds at most, so
/// Ctrl-C waits no longer); larger ones run watched (see the design note).
const INLINE_MAX_POINTS: usize = 256;

/// How often a waiting call runs Python's signal handlers and reports progress.
const WATCH_INTERVAL: Duration = Duration::from_millis(40);

// ---------------------------------------------------------------------------------------------
// Arrays in and out.

/// numpy's `asarray`, looked up once.
fn numpy_asarray(py: Python<'_>) -> PyResult<&Bound<'_, PyAny>> {
    static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    ASARRAY.get_or_try_init(py, || Ok::<_, PyErr>(py.import("numpy")?.getattr("asarray")?.unbind())).map(|f| f.bind(py))
}

/// Reads an `(n, 2)` array-like of coordinates named `name` into `out` (cleared first), without
/// checking the values (the library does).
fn read_points(name: &str, sample: &Bound<'_, PyAny>, out: &mut Vec<Point>) -> PyResult<()> {
    out.clear();
    if let Ok(array) = sample.cast::<PyArray2<f64>>() {
        return read_array(
            name,
            &array.try_readonly().map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?,
            out,
        );
    }
    let py = sample.py();
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    let converted = numpy_asarray(py)?.call((sample,), Some(&kwargs)).map_err(|e| {
        let kind = e.get_type(py).name().map(|n| n.to_string()).unwrap_or_default();
        PyTypeError::new_err(format!(
            "{name}: expected an (n, 2) array of coordinates, got something numpy cannot read as numbers ({kind}: {})",
            e.value(py)
        ))
    })?;
    match converted.cast::<PyArray2<f64>>() {
        Ok(array) => read_array(name, &array.readonly(), out),
        Err(_) => {
            let shape: Vec<usize> = converted.getattr("shape")?.extract()?;
            if shape.iter().product::<usize>() == 0 {
                // `[]` is an empty sample set, whatever its shape says.
                return Ok(());
            }
            Err(shape_error(name, &shape))
        }
    }
}

fn shape_error(name: &str, shape: &[usize]) -> PyErr {
    let shape = match shape {
        [one] => format!("({one},)"),
        _ => format!("({})", shape.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ")),
    };
    PyValueError::new_err(format!("{name}: expected an (n, 2) array of points (x, y), got shape {shape}"))
}

fn read_array(name: &str, array: &PyReadonlyArray2<'_, f64>, out: &mut Vec<Point>) -> PyResult<()> {
    let shape = array.shape();
    if shape[1] != 2 && shape[0] != 0 {
        return Err(shape_error(name, shape));
    }
    // C-contiguous: read in place. (`as_slice` also accepts Fortran order, whose flat data is
    // column by column: hence the explicit check.)
    match array.as_slice() {
        Ok(flat) if array.is_c_contiguous() => out.extend(flat.chunks_exact(2).map(|xy| Point::new(xy[0], xy[1]))),
        // Fortran order, strided views: row by row.
        _ => out.extend(array.as_array().rows().into_iter().map(|row| Point::new(row[0], row[1]))),
    }
    Ok(())
}

/// A sample set from an array-like, or `ValueError` with the library's message.
fn sample_set(name: &str, sample: &Bound<'_, PyAny>) -> PyResult<SampleSet> {
    let mut points = Vec::new();
    read_points(name, sample, &mut points)?;
    SampleSet::new(points).map_err(|e| PyValueError::new_err(format!("{name}: {e}")))
}

/// Points as a new `(n, 2)` float64 array.
fn points_array<'py>(py: Python<'py>, points: &[Point]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y]).collect();
    numpy::ndarray::Array2::from_shape_vec((points.len(), 2), flat)
        .map(|a| numpy::IntoPyArray::into_pyarray(a, py))
        .expect("n × 2 values make an (n, 2) array")
}

// ---------------------------------------------------------------------------------------------
// Errors.

/// The Python exception for a library error: bad input is `ValueError`, as exit code 2 is on the
/// command line. Argument names are the Python ones (`threads` is `workers` here).
fn python_error(error: Error) -> PyErr {
    match error {
        Error::InvalidArgument { name: "threads", message } => PyValueError::new_err(format!("workers: {message}")),
        Error::SampleSet(e) => PyValueError::new_err(format!("sample: {e}")),
        Error::System(message) => PyRuntimeError::new_err(message),
        // Only the watch cancels, and it raises its own exception instead.
        Error::Cancelled => InternalError::new_err("cancelled without a cause"),
        e if e.is_input() => PyValueError::new_err(e.to_string()),
        e => PyRuntimeError::new_err(e.to_string()),
    }
}

fn panic_error(payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let message = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".into());
    InternalError::new_err(format!("internal error in the Jaggies library (please report it): {message}"))
}

/// `workers` as the library's thread count: -1 (or None) for all cores, else at least 1.
fn threads(workers: Option<i64>) -> PyResult<Option<usize>> {
    match workers {
        None | Some(-1) => Ok(None),
        Some(w) if w >= 1 => Ok(Some(usize::try_from(w).unwrap_or(usize::MAX))),
        Some(w) => Err(PyValueError::new_err(format!(
            "workers: {w} is not -1 (all cores) or a number of threads (at least 1)"
        ))),
    }
}

// ---------------------------------------------------------------------------------------------
// Running library work from Python.

/// Runs `work` with the GIL released. `watched`: on a worker thread, the calling thread waking to
/// run the signal handlers and report to `progress` (see the design note); otherwise in this
/// thread, with no progress. A panic becomes `InternalError`.
fn run<T: Send>(
    py: Python<'_>,
    watched: bool,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&dyn Progress) -> Result<T, Error> + Send,
) -> PyResult<T> {
    if !watched {
        let done = AtomicU64::new(0);
        let counter = |units: u64| {
            done.fetch_add(units, Ordering::Relaxed);
            true
        };
        let outcome = py.detach(|| catch_unwind(AssertUnwindSafe(|| work(&counter))));
        // A short call reports its units once, at the end, so that a bar always completes.
        if let (Some(callback), Ok(Ok(_))) = (progress, &outcome) {
            callback.call1((done.load(Ordering::Relaxed),))?;
        }
        return match outcome {
            Ok(result) => result.map_err(python_error),
            Err(payload) => Err(panic_error(payload)),
        };
    }
    let stop = AtomicBool::new(false);
    let done = AtomicU64::new(0);
    let reporter = |units: u64| {
        done.fetch_add(units, Ordering::Relaxed);
        !stop.load(Ordering::Relaxed)
    };
    std::thread::scope(|scope| {
        let (sender, mut receiver) = mpsc::channel();
        let reporter = &reporter;
        std::thread::Builder::new()
            .name("jaggies-worker".into())
            .spawn_scoped(scope, move || {
                let outcome = catch_unwind(AssertUnwindSafe(|| work(reporter)));
                // The receiver outlives the scope; a failed send cannot happen.
                let _ = sender.send(outcome);
            })
            .map_err(|e| PyRuntimeError::new_err(format!("cannot start a worker thread: {e}")))?;
        let mut reported = 0;
        let mut raised: Option<PyErr> = None;
        let outcome = loop {
            // `Receiver` is not `Sync`: it moves into the GIL-free wait and back.
            let (got, back) = py.detach(move || (receiver.recv_timeout(WATCH_INTERVAL), receiver));
            receiver = back;
            let finished = match got {
                Ok(outcome) => Some(outcome),
                Err(mpsc::RecvTimeoutError::Timeout) => None,
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    break Err(Box::new("the worker thread ended without a result") as Box<dyn std::any::Any + Send>)
                }
            };
            if raised.is_none() {
                let now = done.load(Ordering::Relaxed);
                let step = py.check_signals().and_then(|()| match progress {
                    Some(callback) if now > reported => callback.call1((now - reported,)).map(|_| ()),
                    _ => Ok(()),
                });
                reported = now;
                if let Err(e) = step {
                    stop.store(true, Ordering::Relaxed);
                    raised = Some(e);
                }
            }
            if let Some(outcome) = finished {
                break outcome;
            }
        };
        if let Some(e) = raised {
            return Err(e);
        }
        if let (Some(callback), Ok(Ok(_))) = (progress, &outcome) {
            let now = done.load(Ordering::Relaxed);
            if now > reported {
                callback.call1((now - reported,))?;
            }
        }
        match outcome {
            Ok(result) => result.map_err(python_error),
            Err(payload) => Err(panic_error(payload)),
        }
    })
}

// ---------------------------------------------------------------------------------------------
// Results.

/// A half-plane attaining the discrepancy: the part of the plane left of the directed line
/// `through[0] → through[1]`, with or without the line (`closed`).
#[pyclass(module = "jaggies", name = "Witness", frozen)]
struct PyWitness {
    discrepancy: Discrepancy,
}

#[pymethods]
impl PyWitness {
    /// The two exact points on the boundary line, in lexicographic order, as a `(2, 2)` array.
    #[getter]
    fn through<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points_array(py, &self.discrepancy.witness.through)
    }

    /// What each point is: `"sample"` or `"boundary"` (an exact point of the pixel's boundary).
    #[getter]
    fn kinds(&self) -> (&'static str, &'static str) {
        let [a, b] = self.discrepancy.witness.kinds;
        (a.name(), b.name())
    }

    /// Always `"left"`: the half-plane is left of the directed line.
    #[getter]
    fn side(&self) -> &'static str {
        "left"
    }

    /// Whether the points on the line belong to the half-plane.
    #[getter]
    fn closed(&self) -> bool {
        self.discrepancy.witness.closed
    }

    /// The exact area of the half-plane within the pixel, correctly rounded.
    #[getter]
    fn area(&self) -> f64 {
        self.discrepancy.witness.area
    }

    /// The number of samples in the half-plane, with multiplicity.
    #[getter]
    fn count(&self) -> u32 {
        self.discrepancy.witness.count
    }

    /// The half-plane in words.
    #[getter]
    fn description(&self) -> String {
        self.discrepancy.witness.description(self.discrepancy.n)
    }

    /// The part of the pixel inside the half-plane: its polygon's corners, counter-clockwise, as a
    /// `(k, 2)` array (a floating-point construction, for drawing).
    fn polygon<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let [a, b] = self.discrepancy.witness.through;
        let (corners, polygon) = jaggies::construct::clip_pixel_left_of(a, b);
        points_array(py, &polygon[..corners])
    }

    /// The boundary line's chord across the pixel as a `(2, 2)` array, or `None` when the line
    /// only touches the pixel.
    fn chord<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        let [a, b] = self.discrepancy.witness.through;
        jaggies::construct::line_in_pixel(a, b).map(|(u, v)| points_array(py, &[u, v]))
    }

    /// Whether the half-plane holds the point `(x, y)`, decided exactly.
    fn contains(&self, x: f64, y: f64) -> bool {
        self.discrepancy.witness.contains(Point::new(x, y))
    }

    fn __repr__(&self) -> String {
        let w = &self.discrepancy.witness;
        let [a, b] = w.through;
        format!(
            "Witness(through=[[{:?}, {:?}], [{:?}, {:?}]], kinds=('{}', '{}'), side='left', closed={}, area={:?}, count={})",
            a.x,
            a.y,
            b.x,
            b.y,
            w.kinds[0],
            w.kinds[1],
            if w.closed { "True" } else { "False" },
            w.area,
            w.count
        )
    }
}

/// The box attaining the star discrepancy: `[0, x) × [0, y)` (open) or `[0, x] × [0, y]` (closed).
#[pyclass(module = "jaggies", name = "StarWitness", frozen)]
struct PyStarWitness {
    star: StarDiscrepancy,
}

#[pymethods]
impl PyStarWitness {
    /// The box's far corner `(x, y)`.
    #[getter]
    fn corner(&self) -> (f64, f64) {
        (self.star.witness.corner.x, self.star.witness.corner.y)
    }

    /// Closed (holds its far edges: too many points) or open (too few).
    #[getter]
    fn closed(&self) -> bool {
        self.star.witness.closed
    }

    /// `x·y`, correctly rounded.
    #[getter]
    fn area(&self) -> f64 {
        self.star.witness.area
    }

    /// The samples in the box, with multiplicity.
    #[getter]
    fn count(&self) -> u32 {
        self.star.witness.count
    }

    /// The box in words.
    #[getter]
    fn description(&self) -> String {
        self.star.description_of_witness(self.star.n)
    }

    /// Whether the box holds `(x, y)`.
    fn contains(&self, x: f64, y: f64) -> bool {
        let w = &self.star.witness;
        if w.closed {
            x <= w.corner.x && y <= w.corner.y
        } else {
            x < w.corner.x && y < w.corner.y
        }
    }

    fn __repr__(&self) -> String {
        let w = &self.star.witness;
        format!(
            "StarWitness(corner=({:?}, {:?}), closed={}, area={:?}, count={})",
            w.corner.x,
            w.corner.y,
            if w.closed { "True" } else { "False" },
            w.area,
            w.count
        )
    }
}

/// A measure of a sample set: its value and, for the exact measures, the exact fraction and a
/// witness (a half-plane, or a box for the star discrepancy).
#[pyclass(module = "jaggies", name = "Result", frozen)]
struct PyResult_ {
    measured: Measured,
    /// The half-plane algorithm, for the half-plane discrepancy.
    algorithm: Option<&'static str>,
    seconds: f64,
    /// For a search or an optimisation: the set found and the evaluations spent.
    found: Option<Found>,
}

impl PyResult_ {
    fn of(measured: Measured, algorithm: Option<&'static str>, start: Instant) -> PyResult_ {
        PyResult_ { measured, algorithm, seconds: start.elapsed().as_secs_f64(), found: None }
    }

    /// The command line's JSON object for this result.
    fn json(&self) -> serde_json::Value {
        let mut object = match &self.found {
            None => serde_json::to_value(self.measured),
            Some(found) => serde_json::to_value(found),
        }
        .expect("a result serialises");
        if let (Some(algorithm), None) = (self.algorithm, &self.found) {
            object["algorithm"] = algorithm.into();
        }
        object["seconds"] = self.seconds.into();
        object
    }

    fn exact_text(&self) -> Option<String> {
        match &self.measured {
            Measured::HalfPlane(d) => Some(d.exact().to_string()),
            Measured::Star(s) => Some(s.exact().to_string()),
            Measured::Smooth { .. } => None,
        }
    }
}

#[pymethods]
impl PyResult_ {
    /// The value: for the exact measures the exact value correctly rounded to the nearest double.
    #[getter]
    fn value(&self) -> f64 {
        self.measured.value()
    }

    /// The measure's name.
    #[getter]
    fn measure(&self) -> &'static str {
        self.measured.measure().name()
    }

    /// The exact value as a `fractions.Fraction` (`halfplane`, `star`); `None` for the smooth
    /// measures, which are floating point.
    #[getter]
    fn exact<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        match self.exact_text() {
            Some(text) => Ok(Some(py.import("fractions")?.getattr("Fraction")?.call1((text,))?)),
            None => Ok(None),
        }
    }

    /// The number of points, with multiplicity.
    #[getter]
    fn n(&self) -> u32 {
        self.measured.n()
    }

    /// The half-plane algorithm that computed it (all give the same result); `None` for other
    /// measures.
    #[getter]
    fn algorithm(&self) -> Option<&'static str> {
        self.algorithm
    }

    /// Wall time of the computation, in seconds.
    #[getter]
    fn seconds(&self) -> f64 {
        self.seconds
    }

    /// What attains the value: a `Witness` half-plane, a `StarWitness` box, or `None` for the
    /// smooth measures.
    #[getter]
    fn witness(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        Ok(match &self.measured {
            Measured::HalfPlane(d) => Some(Py::new(py, PyWitness { discrepancy: *d })?.into_any()),
            Measured::Star(s) => Some(Py::new(py, PyStarWitness { star: *s })?.into_any()),
            Measured::Smooth { .. } => None,
        })
    }

    /// Evaluations spent, for a search or an optimisation; `None` otherwise.
    #[getter]
    fn evaluations(&self) -> Option<usize> {
        self.found.as_ref().map(|f| f.evaluations)
    }

    /// For a search or an optimisation on another measure: the exact half-plane discrepancy of
    /// the set found; otherwise `None`.
    #[getter]
    fn halfplane(&self) -> Option<f64> {
        self.found.as_ref().map(|f| f.discrepancy.value)
    }

    /// The command line's `--json` object as a dict (the same keys and values).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&self.json()).expect("JSON serialises");
        py.import("json")?.getattr("loads")?.call1((text,))
    }

    fn __float__(&self) -> f64 {
        self.measured.value()
    }

    fn __repr__(&self) -> String {
        let exact = self.exact_text().map(|e| format!(", exact={e}")).unwrap_or_default();
        let algorithm = self.algorithm.map(|a| format!(", algorithm='{a}'")).unwrap_or_default();
        format!(
            "Result(measure='{}', value={:?}{exact}, n={}{algorithm}, seconds={:.6})",
            self.measured.measure(),
            self.measured.value(),
            self.measured.n(),
            self.seconds
        )
    }
}

// ---------------------------------------------------------------------------------------------
// Functions.

/// The exact half-plane discrepancy of `sample` with the named algorithm.
#[pyfunction]
#[pyo3(signature = (sample, algorithm, workers, memory_limit, progress))]
fn halfplane(
    py: Python<'_>,
    sample: &Bound<'_, PyAny>,
    algorithm: &str,
    workers: Option<i64>,
    memory_limit: Option<usize>,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyResult_> {
    let algorithm: Algorithm = algorithm.parse().map_err(|e| PyValueError::new_err(format!("algorithm: {e}")))?;
    let threads = threads(workers)?;
    let set = sample_set("sample", sample)?;
    let defaults = Options::default();
    let options = Options { algorithm, memory_limit: memory_limit.unwrap_or(defaults.memory_limit), threads };
    let watched = set.len() > INLINE_MAX_POINTS;
    let start = Instant::now();
    let d = run(py, watched, progress, |p| discrepancy_with(&set, &options, p))?;
    Ok(PyResult_::of(Measured::HalfPlane(d), Some(algorithm.name()), start))
}

/// `method` of `sample` (any measure).
#[pyfunction]
#[pyo3(signature = (sample, method, workers, progress))]
fn measure(
    py: Python<'_>,
    sample: &Bound<'_, PyAny>,
    method: &str,
    workers: Option<i64>,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyResult_> {
    let measure = parse_measure(method)?;
    let options = Options { threads: threads(workers)?, ..Options::default() };
    let set = sample_set("sample", sample)?;
    let watched = set.len() > INLINE_MAX_POINTS;
    let start = Instant::now();
    let result = run(py, watched, progress, |p| jaggies::measure(&set, measure, &options, p))?;
    let algorithm = (measure == Measure::HalfPlane).then_some(options.algorithm.name());
    Ok(PyResult_::of(result, algorithm, start))
}

/// A smooth measure's value and its gradient, an `(n, 2)` array.
#[pyfunction]
fn gradient<'py>(
    py: Python<'py>,
    sample: &Bound<'py, PyAny>,
    method: &str,
    workers: Option<i64>,
) -> PyResult<(f64, Bound<'py, PyArray2<f64>>)> {
    let measure = parse_measure(method)?;
    let threads = threads(workers)?;
    let set = sample_set("sample", sample)?;
    let watched = set.len() > INLINE_MAX_POINTS;
    let (value, g) = run(py, watched, None, |p| {
        jaggies::parallel::with_threads(threads, || jaggies::measures::gradient(&set, measure, p))?
    })?;
    let points: Vec<Point> = g.iter().map(|&[x, y]| Point::new(x, y)).collect();
    Ok((value, points_array(py, &points)))
}

fn parse_measure(method: &str) -> PyResult<Measure> {
    method.parse().map_err(|e| PyValueError::new_err(format!("method: {e}")))
}

fn parse_symmetry(symmetry: &str) -> PyResult<jaggies::search::Symmetry> {
    symmetry.parse().map_err(python_error)
}

// The Python signatures spell the default refinement as a literal.
const _: () = assert!(jaggies::search::REFINEMENT == 200, "update the refinement=200 defaults");

/// An optimisation's settings from the Python arguments, on the current pool.
fn optimizer(evaluations: usize, seed: u64, measure: &str, symmetry: &str, refinement: usize) -> PyResult<Optimize> {
    Ok(Optimize {
        evaluations,
        seed,
        threads: None,
        measure: parse_measure(measure)?,
        symmetry: parse_symmetry(symmetry)?,
        refinement,
    })
}

/// `n` points of a pattern, as an `(n, 2)` array.
#[pyfunction]
fn sample<'py>(py: Python<'py>, kind: &str, n: usize, seed: u64) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let kind = parse_kind(kind)?;
    let set = run(py, false, None, |_| generate(kind, n, seed))?;
    Ok(points_array(py, set.points()))
}

fn parse_kind(kind: &str) -> PyResult<Kind> {
    kind.parse().map_err(|e| PyValueError::new_err(format!("kind: {e}")))
}

/// The pattern kinds, by name.
#[pyfunction]
fn kinds() -> Vec<&'static str> {
    Kind::NAMES.to_vec()
}

/// The measures, by name.
#[pyfunction]
fn measures() -> Vec<&'static str> {
    Measure::NAMES.to_vec()
}

/// The exact algorithms, by name.
#[pyfunction]
fn algorithms() -> Vec<&'static str> {
    Algorithm::NAMES.to_vec()
}

/// The most square `rows × columns` layout of `n` points the stratified patterns use.
#[pyfunction]
fn strata(n: usize) -> PyResult<(usize, usize)> {
    jaggies::sampling::check_points(n).map_err(python_error)?;
    Ok(layout(n))
}

/// The seed of candidate `k` of a search with `seed` (the `qmc` engines draw their sets so).
#[pyfunction(name = "candidate_seed")]
fn candidate_seed_py(seed: u64, k: usize) -> u64 {
    candidate_seed(seed, k)
}

fn found_result(found: Found, seconds: f64) -> PyResult_ {
    let algorithm = (found.measured.measure() == Measure::HalfPlane).then_some("angular");
    PyResult_ { measured: found.measured, algorithm, seconds, found: Some(found) }
}

/// The best of `candidates` sets of `kind`, by exact discrepancy: `(points, result)`.
#[pyfunction]
#[pyo3(signature = (kind, n, candidates, seed, workers, progress, measure="halfplane"))]
#[allow(clippy::too_many_arguments)]
fn search<'py>(
    py: Python<'py>,
    kind: &str,
    n: usize,
    candidates: usize,
    seed: u64,
    workers: Option<i64>,
    progress: Option<&Bound<'py, PyAny>>,
    measure: &str,
) -> PyResult<(Bound<'py, PyArray2<f64>>, PyResult_)> {
    let measure = parse_measure(measure)?;
    let search = BestOf { kind: parse_kind(kind)?, n, candidates, seed, threads: threads(workers)?, measure };
    let start = Instant::now();
    let found = run(py, true, progress, |p| search.run(p))?;
    let points = points_array(py, &found.points);
    Ok((points, found_result(found, start.elapsed().as_secs_f64())))
}

/// The best of candidates `start..end` of a search: `(k, value)` (a task of a split search).
#[pyfunction]
#[pyo3(signature = (kind, n, candidates, seed, start, end, workers, measure="halfplane"))]
#[allow(clippy::too_many_arguments)]
fn search_range(
    py: Python<'_>,
    kind: &str,
    n: usize,
    candidates: usize,
    seed: u64,
    start: usize,
    end: usize,
    workers: Option<i64>,
    measure: &str,
) -> PyResult<(usize, f64)> {
    let measure = parse_measure(measure)?;
    let search = BestOf { kind: parse_kind(kind)?, n, candidates, seed, threads: threads(workers)?, measure };
    let best = run(py, true, None, |p| search.best_in(start..end, p))?;
    Ok((best.k, best.value))
}

/// Candidate `k` of a search, as the search's result: `(points, result)`.
#[pyfunction]
#[pyo3(signature = (kind, n, candidates, seed, k, measure="halfplane"))]
fn search_candidate<'py>(
    py: Python<'py>,
    kind: &str,
    n: usize,
    candidates: usize,
    seed: u64,
    k: usize,
    measure: &str,
) -> PyResult<(Bound<'py, PyArray2<f64>>, PyResult_)> {
    let measure = parse_measure(measure)?;
    let search = BestOf { kind: parse_kind(kind)?, n, candidates, seed, threads: None, measure };
    let start = Instant::now();
    let found = search.candidate(k).map_err(python_error)?;
    let points = points_array(py, &found.points);
    Ok((points, found_result(found, start.elapsed().as_secs_f64())))
}

/// Simulated annealing on the exact discrepancy from `start`: `(points, result)`.
#[pyfunction]
#[pyo3(signature = (start, evaluations, seed, workers, progress, measure="halfplane", symmetry="auto", refinement=200))]
#[allow(clippy::too_many_arguments)] // one per keyword of the Python signature
fn optimize<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    evaluations: usize,
    seed: u64,
    workers: Option<i64>,
    progress: Option<&Bound<'py, PyAny>>,
    measure: &str,
    symmetry: &str,
    refinement: usize,
) -> PyResult<(Bound<'py, PyArray2<f64>>, PyResult_)> {
    let optimize =
        Optimize { threads: threads(workers)?, ..optimizer(evaluations, seed, measure, symmetry, refinement)? };
    let set = sample_set("start", start)?;
    let begin = Instant::now();
    let found = run(py, true, progress, |p| optimize.run(&set, p))?;
    let points = points_array(py, &found.points);
    Ok((points, found_result(found, begin.elapsed().as_secs_f64())))
}

/// A progressive sequence measured against `references` (one per size): `(points, prefix values)`.
#[pyfunction]
#[pyo3(signature = (references, candidates, moves, seed, progress))]
fn progressive<'py>(
    py: Python<'py>,
    references: Vec<f64>,
    candidates: usize,
    moves: usize,
    seed: u64,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Vec<f64>)> {
    let settings = jaggies::search::progressive::Progressive { candidates, moves, seed };
    let sequence = run(py, true, progress, |p| settings.build(&references, p))?;
    Ok((points_array(py, &sequence.points), sequence.prefix_values))
}

/// The chains of an optimisation run with these settings (for splitting it over tasks), the
/// settings checked first (against a start of `n` points when given).
#[pyfunction]
#[pyo3(signature = (evaluations, seed, measure="halfplane", symmetry="auto", n=None))]
fn optimize_chains(evaluations: usize, seed: u64, measure: &str, symmetry: &str, n: Option<usize>) -> PyResult<usize> {
    if evaluations == 0 {
        return Err(PyValueError::new_err("evaluations: at least one evaluation"));
    }
    // The refinement runs after the chains (in `optimize_best`): it changes neither their
    // number nor the checks.
    let optimize = optimizer(evaluations, seed, measure, symmetry, 0)?;
    if let Some(n) = n {
        optimize.check(n).map_err(python_error)?;
    }
    Ok(optimize.chains())
}

/// Chain `chain` of an optimisation run from `start`, on the calling thread: `(points, value,
/// evaluations)`.
#[pyfunction]
#[pyo3(signature = (start, evaluations, seed, chain, measure="halfplane", symmetry="auto"))]
fn optimize_chain<'py>(
    py: Python<'py>,
    start: &Bound<'py, PyAny>,
    evaluations: usize,
    seed: u64,
    chain: usize,
    measure: &str,
    symmetry: &str,
) -> PyResult<(Bound<'py, PyArray2<f64>>, f64, usize)> {
    let optimize = optimizer(evaluations, seed, measure, symmetry, 0)?;
    let set = sample_set("start", start)?;
    let found = run(py, true, None, |p| optimize.chain(&set, chain, p))?;
    Ok((points_array(py, &found.points), found.value, found.evaluations))
}

/// The result of an optimisation run from its chains, in order, after the minimax refinement of
/// the best: `(points, result)`, as [`optimize`] returns.
#[pyfunction]
#[pyo3(signature = (evaluations, seed, chains, seconds, measure="halfplane", symmetry="auto", refinement=200))]
#[allow(clippy::too_many_arguments)] // one per keyword of the Python signature
fn optimize_best<'py>(
    py: Python<'py>,
    evaluations: usize,
    seed: u64,
    chains: Vec<(Bound<'py, PyAny>, f64, usize)>,
    seconds: f64,
    measure: &str,
    symmetry: &str,
    refinement: usize,
) -> PyResult<(Bound<'py, PyArray2<f64>>, PyResult_)> {
    let optimize = optimizer(evaluations, seed, measure, symmetry, refinement)?;
    let chains = chains
        .into_iter()
        .enumerate()
        .map(|(c, (points, value, evaluations))| {
            let set = sample_set(&format!("chains[{c}]"), &points)?;
            Ok(jaggies::search::Chain { points: set.points().to_vec(), value, evaluations })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let found = run(py, true, None, |p| optimize.best_of_chains(chains, p))?;
    let points = points_array(py, &found.points);
    Ok((points, found_result(found, seconds)))
}

/// The budget of an atlas build, its settings checked for `n` points (what `Optimize` would
/// refuse is refused here, before any work).
fn atlas_budget(
    n: usize,
    evaluations: usize,
    seed: u64,
    measure: &str,
    symmetry: &str,
    refinement: usize,
    start: &str,
) -> PyResult<jaggies::atlas::Budget> {
    let optimize = optimizer(evaluations, seed, measure, symmetry, refinement)?;
    jaggies::sampling::check_points(n).map_err(python_error)?;
    optimize.check(n).map_err(python_error)?;
    let start = start.parse::<jaggies::atlas::Start>().map_err(|e| PyValueError::new_err(format!("start: {e}")))?;
    Ok(jaggies::atlas::Budget {
        evaluations,
        seed,
        measure: optimize.measure,
        symmetry: optimize.symmetry,
        refinement,
        start,
    })
}

/// The entry a split start splits, from the text of its file `name` (checked exactly), or
/// `None` for the other starts; a `ValueError` when a split start cannot serve `n`.
fn atlas_coarse(
    budget: &jaggies::atlas::Budget,
    n: usize,
    name: &str,
    coarse: Option<&str>,
) -> PyResult<Option<jaggies::atlas::Entry>> {
    if budget.start != jaggies::atlas::Start::Split {
        return Ok(None);
    }
    let entry = coarse.map(|text| atlas_entry(name, text)).transpose()?;
    // The library's own refusals (n not divisible by 4, no entry or the wrong one), before any work.
    match budget.start_set(n, entry.as_ref(), &jaggies::progress::Quiet) {
        Ok(_) => Ok(entry),
        Err(e) => Err(python_error(e)),
    }
}

/// Whether an atlas build must search size `n`: false when `existing` (the text of the entry
/// file `name`, if there is one) came from this same build. The settings are checked for `n`,
/// and an existing entry must be an entry of this measure and size whose claims hold exactly:
/// a `ValueError` naming the file and line otherwise. A split start (`start="split"`) needs
/// `coarse`, the text of the entry for `n/4` points (checked the same way, named `coarse_name`).
#[pyfunction]
#[pyo3(signature = (n, evaluations, seed, measure, symmetry, name, existing=None, refinement=200, start="cmj", coarse=None, coarse_name="coarse entry"))]
#[allow(clippy::too_many_arguments)] // one per keyword of the Python signature
fn atlas_plan(
    n: usize,
    evaluations: usize,
    seed: u64,
    measure: &str,
    symmetry: &str,
    name: &str,
    existing: Option<&str>,
    refinement: usize,
    start: &str,
    coarse: Option<&str>,
    coarse_name: &str,
) -> PyResult<bool> {
    let budget = atlas_budget(n, evaluations, seed, measure, symmetry, refinement, start)?;
    atlas_coarse(&budget, n, coarse_name, coarse)?;
    let Some(text) = existing else { return Ok(true) };
    let entry = atlas_entry(name, text)?;
    if entry.measure != budget.measure || entry.n() != n {
        return Err(PyValueError::new_err(format!(
            "{name}: an entry of {} with n = {}, not of {} with n = {n}",
            entry.measure,
            entry.n(),
            budget.measure
        )));
    }
    Ok(!budget.made(&entry))
}

/// An entry's text parsed and its claims verified exactly, or a `ValueError` naming `name`.
fn atlas_entry(name: &str, text: &str) -> PyResult<jaggies::atlas::Entry> {
    let fail = |e: jaggies::atlas::EntryError| PyValueError::new_err(format!("{name}: {e}"));
    let entry = jaggies::atlas::Entry::parse(text).map_err(fail)?;
    entry.verify().map_err(fail)?;
    Ok(entry)
}

/// The entry an atlas build finds for `n` points (`jaggies atlas build --sizes n`, bit for bit),
/// as the text of its file; without the GIL, on `workers` threads (-1 or None: all cores). The entry
/// never depends on them. A split start needs `coarse`, as for `atlas_plan`.
#[pyfunction]
#[pyo3(signature = (n, evaluations, seed, measure, symmetry, workers, refinement=200, start="cmj", coarse=None))]
#[allow(clippy::too_many_arguments)] // one per keyword of the Python signature
fn atlas_search(
    py: Python<'_>,
    n: usize,
    evaluations: usize,
    seed: u64,
    measure: &str,
    symmetry: &str,
    workers: Option<i64>,
    refinement: usize,
    start: &str,
    coarse: Option<&str>,
) -> PyResult<String> {
    let budget = atlas_budget(n, evaluations, seed, measure, symmetry, refinement, start)?;
    let coarse = atlas_coarse(&budget, n, "coarse entry", coarse)?;
    let threads = threads(workers)?;
    let entry =
        run(py, true, None, |p| jaggies::parallel::with_threads(threads, || budget.search(n, coarse.as_ref(), p))?)?;
    Ok(entry.to_text())
}

/// The value an entry text claims (checked exactly).
#[pyfunction]
fn atlas_value(text: &str) -> PyResult<f64> {
    Ok(atlas_entry("entry", text)?.value)
}

/// Whether the entry text `new` is strictly better than the entry text `old` (exactly, for the
/// exact measures): when an atlas build replaces `old`.
#[pyfunction]
fn atlas_improves(new: &str, old: &str) -> PyResult<bool> {
    let (new, old) = (atlas_entry("new", new)?, atlas_entry("old", old)?);
    if (new.measure, new.n()) != (old.measure, old.n()) {
        return Err(PyValueError::new_err("new, old: entries of different measures or sizes"));
    }
    Ok(new.improves_on(&old))
}

/// The sizes the built-in atlas has an entry (or, with `pools`, a pool) for under `measure`,
/// ascending.
#[pyfunction]
#[pyo3(signature = (measure="halfplane", pools=false))]
fn atlas_sizes(measure: &str, pools: bool) -> PyResult<Vec<usize>> {
    let measure = atlas_measure(measure)?;
    Ok(if pools { jaggies_atlas_data::pool_sizes(measure) } else { jaggies_atlas_data::sizes(measure) })
}

/// The built-in atlas entry of `n` points under `measure`, its claims verified afresh (without
/// the GIL): `(points, result)`, the result a fresh exact evaluation of the points returned.
#[pyfunction]
#[pyo3(signature = (n, measure="halfplane"))]
fn best<'py>(py: Python<'py>, n: usize, measure: &str) -> PyResult<(Bound<'py, PyArray2<f64>>, PyResult_)> {
    let measure = atlas_measure(measure)?;
    let entry = jaggies_atlas_data::entry(measure, n).ok_or_else(|| no_atlas_size("entry", measure, n))?;
    let name = jaggies::atlas::file_name(measure, n);
    // The package's own data, checked by the tests it was built with: not the caller's input.
    let entry = entry.map_err(|e| InternalError::new_err(format!("the built-in {name} does not read: {e}")))?;
    let start = Instant::now();
    let measured = py
        .detach(|| entry.verify())
        .map_err(|e| InternalError::new_err(format!("the built-in {name} fails its check: {e}")))?;
    let algorithm = (measure == Measure::HalfPlane).then_some(Options::default().algorithm.name());
    Ok((points_array(py, &entry.points), PyResult_::of(measured, algorithm, start)))
}

/// The text of the built-in atlas entry of `n` points under `measure` (its file, as
/// `jaggies best -n N` prints it), or `None` when the atlas has none: for the cluster's split
/// start, which falls back on it as the command line does.
#[pyfunction]
#[pyo3(signature = (n, measure="halfplane"))]
fn atlas_text(n: usize, measure: &str) -> PyResult<Option<&'static str>> {
    Ok(jaggies_atlas_data::entry_text(atlas_measure(measure)?, n))
}

/// The built-in atlas's half-plane values at sizes `1..=n`: the references of a progressive
/// sequence of `n` points, as `jaggies atlas progressive -n N` takes them.
#[pyfunction]
fn progressive_references(n: usize) -> PyResult<Vec<f64>> {
    jaggies_atlas_data::progressive_references(n).map_err(|e| match e {
        Error::InvalidArgument { name: "n", message } => PyValueError::new_err(format!("references: {message}")),
        e => python_error(e),
    })
}

/// The built-in pool of `n` points under `measure`: a `(k, n, 2)` array of `k` distinct sets,
/// each within 5% of the entry's value (the test suite checks every one exactly).
#[pyfunction]
#[pyo3(signature = (n, measure="halfplane"))]
fn pool<'py>(py: Python<'py>, n: usize, measure: &str) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let measure = atlas_measure(measure)?;
    let name = jaggies_atlas_data::pool_file_name(measure, n);
    let pool = jaggies_atlas_data::pool(measure, n)
        .ok_or_else(|| no_atlas_size("pool", measure, n))?
        .map_err(|e| InternalError::new_err(format!("the built-in {name} does not read: {e}")))?;
    let rows: Vec<Vec<Vec<f64>>> =
        pool.members.iter().map(|m| m.points.iter().map(|&[x, y]| vec![x, y]).collect()).collect();
    PyArray3::from_vec3(py, &rows).map_err(|e| InternalError::new_err(format!("the built-in {name}: {e}")))
}

/// `measure` parsed, or a `ValueError` naming the argument.
fn atlas_measure(measure: &str) -> PyResult<Measure> {
    measure.parse().map_err(|e| PyValueError::new_err(format!("measure: {e}")))
}

/// The `ValueError` for a size the built-in atlas lacks, naming the sizes it has.
fn no_atlas_size(what: &str, measure: Measure, n: usize) -> PyErr {
    let sizes =
        if what == "pool" { jaggies_atlas_data::pool_sizes(measure) } else { jaggies_atlas_data::sizes(measure) };
    if sizes.is_empty() {
        return PyValueError::new_err(format!("measure: the atlas has no {what} of the {measure} measure"));
    }
    PyValueError::new_err(format!(
        "n: the atlas has no {measure} {what} of {n} points (it has {})",
        jaggies_atlas_data::describe_sizes(&sizes)
    ))
}

/// Why the split-start entry `text` would no longer be reproduced by its command, given the
/// text of the entry of the size it was split from as it stands now (`None`: there is none);
/// `None` when it would, and for entries of the other starts (`jaggies atlas check`'s note).
#[pyfunction]
#[pyo3(signature = (text, coarse_now=None))]
fn atlas_stale_split(text: &str, coarse_now: Option<&str>) -> PyResult<Option<String>> {
    let entry = jaggies::atlas::Entry::parse(text).map_err(|e| PyValueError::new_err(format!("text: {e}")))?;
    // A coarse entry that does not read is part of the answer, not an error of the call.
    Ok(entry.stale_split(coarse_now.map(jaggies::atlas::Entry::parse).as_ref()))
}

/// The size of the entry the split-start entry `text` was split from; `None` for other starts.
#[pyfunction]
fn atlas_split_from(text: &str) -> PyResult<Option<usize>> {
    let entry = jaggies::atlas::Entry::parse(text).map_err(|e| PyValueError::new_err(format!("text: {e}")))?;
    Ok(entry.split_from().map(|(m, _)| m))
}

/// The exact half-plane discrepancy, reusing its buffers across calls: the fastest way to measure
/// many small sets from Python (one per thread: a second thread using the same evaluator at the
/// same time gets an error).
#[pyclass(module = "jaggies", name = "Evaluator")]
struct PyEvaluator {
    inner: jaggies::Evaluator,
    points: Vec<Point>,
}

#[pymethods]
impl PyEvaluator {
    #[new]
    fn new() -> PyEvaluator {
        PyEvaluator { inner: jaggies::Evaluator::new(), points: Vec::new() }
    }

    /// The exact half-plane discrepancy of `sample`, correctly rounded.
    fn __call__(&mut self, py: Python<'_>, sample: &Bound<'_, PyAny>) -> PyResult<f64> {
        Ok(self.discrepancy(py, sample)?.value)
    }

    /// The full result (value, exact fraction, witness) of `sample`.
    fn evaluate(&mut self, py: Python<'_>, sample: &Bound<'_, PyAny>) -> PyResult<PyResult_> {
        let start = Instant::now();
        let d = self.discrepancy(py, sample)?;
        Ok(PyResult_::of(Measured::HalfPlane(d), Some("angular"), start))
    }

    fn __repr__(&self) -> &'static str {
        "Evaluator()"
    }
}

impl PyEvaluator {
    fn discrepancy(&mut self, py: Python<'_>, sample: &Bound<'_, PyAny>) -> PyResult<Discrepancy> {
        read_points("sample", sample, &mut self.points)?;
        let (inner, points) = (&mut self.inner, &self.points);
        if points.len() <= INLINE_MAX_POINTS {
            return run(py, false, None, |_| inner.evaluate_points(points));
        }
        // A large set: the angular sweep, which can be cancelled (the evaluator's own loop cannot),
        // with the same result.
        let set = SampleSet::new(points.clone()).map_err(|e| PyValueError::new_err(format!("sample: {e}")))?;
        run(py, true, None, |p| discrepancy_with(&set, &Options::default(), p))
    }
}

/// The Rust side of the per-call overhead benchmark: sets converted once, then evaluated in a Rust
/// loop with one evaluator, as a Rust user's search loop would (`benchmarks/`).
#[pyclass(module = "jaggies", name = "_RustLoop")]
struct RustLoop {
    sets: Vec<Vec<Point>>,
    evaluator: jaggies::Evaluator,
}

#[pymethods]
impl RustLoop {
    #[new]
    fn new(samples: Vec<Bound<'_, PyAny>>) -> PyResult<RustLoop> {
        let sets =
            samples.iter().map(|s| sample_set("sample", s).map(SampleSet::into_points)).collect::<PyResult<_>>()?;
        Ok(RustLoop { sets, evaluator: jaggies::Evaluator::new() })
    }

    /// Evaluates every set once; the sum of the values.
    fn run(&mut self) -> PyResult<f64> {
        let mut sum = 0.0;
        for set in &self.sets {
            sum += self.evaluator.evaluate_points(set).map_err(python_error)?.value;
        }
        Ok(sum)
    }
}

/// A power spectrum: the periodogram on the integer frequencies up to `radius`, its radial average
/// and its anisotropy.
#[pyclass(module = "jaggies", name = "Spectrum", frozen)]
struct PySpectrum {
    spectrum: jaggies::measures::spectrum::Spectrum,
}

#[pymethods]
impl PySpectrum {
    /// The periodogram `P(k)` as a `(2R + 1, 2R + 1)` array: row `k_y + R`, column `k_x + R`.
    #[getter]
    fn power<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let side = 2 * self.spectrum.radius + 1;
        numpy::ndarray::Array2::from_shape_vec((side, side), self.spectrum.power.clone())
            .map(|a| numpy::IntoPyArray::into_pyarray(a, py))
            .expect("(2R + 1)² values")
    }

    /// The radial average over the rings `ρ ≤ |k| < ρ + 1`, `ρ = 0..R` (`k = 0` left out).
    #[getter]
    fn radial<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_slice(py, &self.spectrum.radial)
    }

    /// The anisotropy of each ring: its variance divided by its squared mean.
    #[getter]
    fn anisotropy<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_slice(py, &self.spectrum.anisotropy)
    }

    /// The largest `|k_x|`, `|k_y|`.
    #[getter]
    fn radius(&self) -> usize {
        self.spectrum.radius
    }

    /// Points per realisation.
    #[getter]
    fn n(&self) -> usize {
        self.spectrum.n
    }

    /// Realisations averaged.
    #[getter]
    fn realisations(&self) -> usize {
        self.spectrum.realisations
    }

    fn __repr__(&self) -> String {
        format!(
            "Spectrum(n={}, realisations={}, radius={})",
            self.spectrum.n, self.spectrum.realisations, self.spectrum.radius
        )
    }
}

/// The spectrum of a sample, or of `realisations` sets of `kind`.
#[pyfunction]
#[pyo3(signature = (sample, kind, n, realisations, radius, seed, progress))]
#[allow(clippy::too_many_arguments)]
fn spectrum(
    py: Python<'_>,
    sample: Option<&Bound<'_, PyAny>>,
    kind: Option<&str>,
    n: Option<usize>,
    realisations: usize,
    radius: Option<usize>,
    seed: u64,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<PySpectrum> {
    use jaggies::measures::spectrum::{default_radius, of_kind, spectrum as of_sets};
    let spectrum = match (sample, kind) {
        (Some(sample), None) => {
            if realisations != 1 {
                return Err(PyValueError::new_err(
                    "realisations: a sample is one realisation; give kind= to average several",
                ));
            }
            let set = sample_set("sample", sample)?;
            if let Some(n) = n.filter(|&n| n != set.len()) {
                return Err(PyValueError::new_err(format!("n: the sample has {} points, not {n}", set.len())));
            }
            let radius = radius.unwrap_or_else(|| default_radius(set.len()));
            let sets = [set.into_points()];
            run(py, true, progress, |p| of_sets(&sets, radius, p))?
        }
        (None, Some(kind)) => {
            let kind = parse_kind(kind)?;
            let n = n.ok_or_else(|| PyValueError::new_err("n: the number of points is needed with kind"))?;
            let radius = radius.unwrap_or_else(|| default_radius(n));
            run(py, true, progress, |p| of_kind(kind, n, realisations, seed, radius, p))?
        }
        _ => return Err(PyValueError::new_err("sample, kind: give a sample, or kind= and n=, not both")),
    };
    Ok(PySpectrum { spectrum })
}

/// A sample set in the command line's text format (`x y` per line, comments, a header), as an
/// `(n, 2)` array; `ValueError` naming `name` and the line otherwise.
#[pyfunction]
fn read_text<'py>(py: Python<'py>, text: &str, name: &str) -> PyResult<Bound<'py, PyArray2<f64>>> {
    // Where, as the command line says it: `file:line: message`.
    let set: SampleSet = text.parse().map_err(|e: jaggies::text::ParseError| match e.line {
        Some(line) => PyValueError::new_err(format!("{name}:{line}: {}", e.message)),
        None => PyValueError::new_err(format!("{name}: {}", e.message)),
    })?;
    Ok(points_array(py, set.points()))
}

/// The number of centres (distinct points) of `sample`: the range `partial` splits.
#[pyfunction]
fn centres(sample: &Bound<'_, PyAny>) -> PyResult<usize> {
    Ok(jaggies::discrepancy::partial::centres(&sample_set("sample", sample)?))
}

/// The partial sweep of centres `start..end`, as the JSON `jaggies discrepancy --partial` writes.
#[pyfunction]
fn partial(
    py: Python<'_>,
    sample: &Bound<'_, PyAny>,
    start: usize,
    end: usize,
    workers: Option<i64>,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<String> {
    let set = sample_set("sample", sample)?;
    let threads = threads(workers)?;
    let p = run(py, true, progress, |p| {
        jaggies::parallel::with_threads(threads, || jaggies::discrepancy::partial::partial(&set, start..end, p))?
    })?;
    Ok(serde_json::to_string(&p).expect("a partial serialises"))
}

/// The discrepancy from partials (JSON texts) covering every centre once; `seconds`, when given,
/// is the whole computation's time (the partials' included).
#[pyfunction]
#[pyo3(signature = (sample, partials, seconds=None))]
fn merge(sample: &Bound<'_, PyAny>, partials: Vec<String>, seconds: Option<f64>) -> PyResult<PyResult_> {
    let start = Instant::now();
    let set = sample_set("sample", sample)?;
    let parsed = partials
        .iter()
        .enumerate()
        .map(|(k, text)| {
            serde_json::from_str::<jaggies::discrepancy::partial::Partial>(text)
                .map_err(|e| PyValueError::new_err(format!("partials[{k}]: not a partial: {e}")))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let d = jaggies::discrepancy::partial::merge(&set, &parsed).map_err(python_error)?;
    let mut result = PyResult_::of(Measured::HalfPlane(d), Some("angular"), start);
    if let Some(seconds) = seconds {
        result.seconds = seconds;
    }
    Ok(result)
}

/// Panics inside the library boundary, to test that a panic becomes `InternalError`.
#[pyfunction]
fn _panic_for_tests(py: Python<'_>, watched: bool) -> PyResult<()> {
    run(py, watched, None, |_| -> Result<(), Error> { panic!("a deliberate panic, for the tests") })
}

/// The compiled half of the `jaggies` package.
#[pymodule]
fn _jaggies(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("InternalError", m.py().get_type::<InternalError>())?;
    m.add_class::<PyResult_>()?;
    m.add_class::<PyWitness>()?;
    m.add_class::<PyStarWitness>()?;
    m.add_class::<PyEvaluator>()?;
    m.add_class::<RustLoop>()?;
    m.add_class::<PySpectrum>()?;
    for f in [
        wrap_pyfunction!(halfplane, m)?,
        wrap_pyfunction!(measure, m)?,
        wrap_pyfunction!(gradient, m)?,
        wrap_pyfunction!(measures, m)?,
        wrap_pyfunction!(sample, m)?,
        wrap_pyfunction!(kinds, m)?,
        wrap_pyfunction!(algorithms, m)?,
        wrap_pyfunction!(strata, m)?,
        wrap_pyfunction!(candidate_seed_py, m)?,
        wrap_pyfunction!(search, m)?,
        wrap_pyfunction!(search_range, m)?,
        wrap_pyfunction!(search_candidate, m)?,
        wrap_pyfunction!(optimize_chains, m)?,
        wrap_pyfunction!(optimize_chain, m)?,
        wrap_pyfunction!(optimize_best, m)?,
        wrap_pyfunction!(spectrum, m)?,
        wrap_pyfunction!(centres, m)?,
        wrap_pyfunction!(read_text, m)?,
        wrap_pyfunction!(partial, m)?,
        wrap_pyfunction!(merge, m)?,
        wrap_pyfunction!(optimize, m)?,
        wrap_pyfunction!(progressive, m)?,
        wrap_pyfunction!(atlas_plan, m)?,
        wrap_pyfunction!(atlas_search, m)?,
        wrap_pyfunction!(atlas_improves, m)?,
        wrap_pyfunction!(atlas_value, m)?,
        wrap_pyfunction!(atlas_sizes, m)?,
        wrap_pyfunction!(best, m)?,
        wrap_pyfunction!(atlas_text, m)?,
        wrap_pyfunction!(progressive_references, m)?,
        wrap_pyfunction!(atlas_stale_split, m)?,
        wrap_pyfunction!(atlas_split_from, m)?,
        wrap_pyfunction!(pool, m)?,
        wrap_pyfunction!(_panic_for_tests, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
