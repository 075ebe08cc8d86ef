//! The arrangement of the dual lines of a sample set, in a DCEL, built by walking zones.
//!
//! # Design note
//!
//! *What.* For distinct sample points `p`, the dual lines `p*: y = px·x − py` ([`crate::dual`]) cut
//! the plane into vertices (crossings of dual lines: primal lines through two or more sample
//! points), edges and faces. [`Arrangement`] holds that subdivision with its topology in a [`Dcel`]
//! and its geometry as combinatorial labels: a vertex is a [`VertexKind`] naming the lines that
//! define it, an edge knows the line it lies on. No coordinate is ever computed to build it.
//!
//! *The frame at infinity.* Every dual line is non-vertical, so it has an end at `x = −∞` and one
//! at `x = +∞`. These ends are vertices of a circle around the whole arrangement, in the order of
//! their lines at infinity: right ends from bottom to top (by slope, then intercept), then left ends
//! from top to bottom ([`crate::predicates::cmp_dual_at_plus_infinity`] and `..._minus_infinity`).
//! The circle contains every vertex, however far away (nearly parallel dual lines meet at huge
//! coordinates), and parallel lines get distinct ends ordered by intercept. An end lies above a
//! line exactly when its own line is above that line at the same infinity, so even the frame is
//! decided by exact comparisons.
//!
//! *Construction by zone walking* (`Arrangement::insert`). A new line `ℓ` enters through the frame
//! edge between the two ends where the sides change from above `ℓ` to below it. From there it crosses
//! one face after another: walking the current face counter-clockwise from where `ℓ` entered, the
//! vertices are below `ℓ` until the first one on `ℓ` (then `ℓ` leaves through that vertex) or above
//! it (then `ℓ` leaves through the edge just walked, which is split at a new crossing). The face is
//! split along `ℓ`, and the walk continues in the face beyond. At an existing vertex, the face beyond
//! is the wedge that holds `ℓ`'s direction, found by comparing slopes. The walk ends at the frame.
//! Every decision is [`crate::predicates::dual_line_above_vertex`] (an `orient2d` of three sample
//! points), a comparison at infinity, or a comparison of slopes.
//!
//! *Complexity.* Inserting the `i`-th line costs its zone: the faces it crosses, whose total size is
//! `O(i)` by the zone theorem (Chazelle, Guibas and Lee 1985; Edelsbrunner, O'Rourke and Seidel
//! 1986; the course material proves at most `5i` left-bounding edges). So the arrangement of `n` lines is built
//! in `O(n²)` time, and holds `O(n²)` memory. [`Arrangement::zone_visits`] records the half-edges each
//! insertion visited, and the tests check the bound.
//!
//! *Degeneracies.* Parallel lines (points with equal `x`) never meet; their ends are distinct.
//! Concurrent lines (collinear points) meet at one vertex, found exactly (`orient2d = 0`) by the
//! later lines' walks. Coincident lines (duplicate points) are inserted once, with a multiplicity.
//!
//! *Levels* ([`levels`]). The level of a vertex is the number of dual lines strictly above it, with
//! multiplicity: the number of sample points strictly below the primal line.

pub mod dcel;
pub mod levels;
pub(crate) mod sweep;

pub use dcel::{Dcel, EdgeId, FaceId, HalfEdgeId, HalfEdgeRef, Invalid, VertexId};

use crate::error::Error;
use crate::predicates::{
    cmp_dual_at_minus_infinity, cmp_dual_at_plus_infinity, cmp_f64, dual_line_above_vertex, Point, Sign,
};
use crate::sample_set::{Distinct, SampleSet};
use std::cmp::Ordering;

/// What a vertex of the arrangement is, by the lines that define it (indices into
/// [`Arrangement::lines`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VertexKind {
    /// The crossing of two dual lines; others may pass through it too.
    Crossing(u32, u32),
    /// A line's end at `x = −∞`: a vertex of the frame.
    LeftEnd(u32),
    /// A line's end at `x = +∞`: a vertex of the frame.
    RightEnd(u32),
}

/// The line an edge lies on, or this for the edges of the frame.
pub const FRAME: u32 = u32::MAX;

/// The arrangement of the dual lines of distinct points.
#[derive(Clone, Debug)]
pub struct Arrangement {
    dcel: Dcel,
    /// The primal point of each dual line, in insertion order.
    lines: Vec<Point>,
    multiplicity: Vec<u32>,
    vertices: Vec<VertexKind>,
    /// Per edge: the line it lies on, or [`FRAME`].
    edge_line: Vec<u32>,
    /// Per line: its vertices at `x = −∞` and `x = +∞`.
    left_end: Vec<VertexId>,
    right_end: Vec<VertexId>,
    /// The forward frame half-edge leaving the lowest left end, where the search for a new line's
    /// entry starts (lines inserted by increasing slope enter right there).
    bottom_frame: HalfEdgeId,
    /// Half-edges visited by the zone walk of each insertion.
    zone_visits: Vec<u32>,
    /// Room to reserve in the DCEL: (vertices, edges, faces).
    reserve: (usize, usize, usize),
}

/// An arrangement with the record of its construction ([`Arrangement::construction`]).
#[derive(Clone, Debug)]
pub struct Construction {
    /// The finished arrangement.
    pub arrangement: Arrangement,
    /// Per line, in insertion order (the order of [`Arrangement::lines`]): its zone walk.
    pub steps: Vec<ZoneStep>,
}

/// The zone walk that inserted one line.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ZoneStep {
    /// The half-edges the walk visited, in order, as they were when visited: the boundaries of
    /// the faces of the earlier lines' arrangement that the new line crosses (the part the walk
    /// needs), and the edges around the vertices it passes through.
    pub visited: Vec<VisitedEdge>,
}

/// A half-edge as a zone walk saw it: the line it lies on and its two ends, named by the lines
/// that define them (stable while later insertions split the edge).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VisitedEdge {
    /// The line it lies on (an index into [`Arrangement::lines`]), or [`FRAME`].
    pub line: u32,
    /// Where it starts.
    pub from: VertexKind,
    /// Where it ends.
    pub to: VertexKind,
}

/// What an insertion tells about the half-edges its zone walk visits.
trait Trace {
    fn visit(&mut self, arrangement: &Arrangement, h: HalfEdgeId);
}

impl Trace for () {
    #[inline(always)]
    fn visit(&mut self, _: &Arrangement, _: HalfEdgeId) {}
}

impl Trace for Vec<VisitedEdge> {
    fn visit(&mut self, a: &Arrangement, h: HalfEdgeId) {
        self.push(VisitedEdge {
            line: a.edge_line[h.edge().index()],
            from: a.vertices[a.dcel.origin(h).index()],
            to: a.vertices[a.dcel.destination(h).index()],
        });
    }
}

/// The numbers of elements of an arrangement of lines, counted as the lines' own subdivision of the
/// plane (not the frame): vertices are crossings, edges the pieces of lines between them (unbounded
/// pieces included), faces the regions of the plane (unbounded ones included).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Counts {
    /// Distinct dual lines (distinct sample points).
    pub lines: usize,
    /// Crossings of dual lines.
    pub vertices: usize,
    /// Pieces of lines between crossings, the unbounded ones included.
    pub edges: usize,
    /// Regions of the plane, the unbounded ones included.
    pub faces: usize,
}

/// A request for an arrangement larger than the memory limit allows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TooLarge {
    /// Distinct lines the arrangement would have.
    pub lines: usize,
    /// The memory it would need.
    pub estimated_bytes: usize,
    /// The limit that was exceeded: the caller's, or less if less is available.
    pub limit_bytes: usize,
    /// What set the limit: `None` for the caller's own limit.
    pub limited_by: Option<crate::memory::Source>,
}

impl std::fmt::Display for TooLarge {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::memory::format_bytes;
        let limit = match self.limited_by {
            None => format!("the memory limit of {}", format_bytes(self.limit_bytes as u64)),
            Some(source) => format!("the {} this process can use ({source})", format_bytes(self.limit_bytes as u64)),
        };
        write!(
            f,
            "the arrangement of {} lines needs about {}, over {limit}; use the sweep or angular \
             algorithm (O(n) memory, the same exact result) or raise the limit",
            self.lines,
            format_bytes(self.estimated_bytes as u64),
        )
    }
}

impl std::error::Error for TooLarge {}

/// Upper bounds on the numbers of vertices, edges and faces (frame included) of an arrangement of
/// `m` distinct lines: those of general position.
fn element_bounds(m: usize) -> (usize, usize, usize) {
    let crossings = m * m.saturating_sub(1) / 2;
    (crossings + 2 * m, m * m + 2 * m, crossings + m + 2)
}

impl Arrangement {
    /// The memory an arrangement of `m` distinct lines needs at most, its levels included: the
    /// capacities [`Arrangement::build`] reserves, so the estimate is also the peak.
    pub fn estimated_bytes(m: usize) -> usize {
        let (v, e, f) = element_bounds(m);
        Dcel::bytes_for(v, e, f)
            + v * std::mem::size_of::<VertexKind>()
            + e * 4
            + m * (std::mem::size_of::<Point>() + 4 * 4)
            + levels::Levels::bytes_for(v)
    }

    /// Whether an arrangement of `lines` distinct lines fits in `limit` bytes and in the memory this
    /// process can use ([`crate::memory::available`]), before anything is allocated.
    pub fn check_memory(lines: usize, limit: usize) -> Result<(), TooLarge> {
        let estimated_bytes = Arrangement::estimated_bytes(lines);
        let refuse = |limit_bytes: usize, limited_by| Err(TooLarge { lines, estimated_bytes, limit_bytes, limited_by });
        if estimated_bytes > limit {
            return refuse(limit, None);
        }
        if let Some((available, source)) = crate::memory::available() {
            if estimated_bytes as u64 > available {
                return refuse(available as usize, Some(source));
            }
        }
        if !crate::memory::can_allocate(estimated_bytes) {
            return refuse(estimated_bytes, Some(crate::memory::Source::Allocation));
        }
        Ok(())
    }

    /// The arrangement of the dual lines of `set`'s distinct points, within
    /// [`crate::discrepancy::arrangement::DEFAULT_MEMORY_LIMIT`].
    ///
    /// ```
    /// use jaggies::{arrangement::Arrangement, SampleSet};
    ///
    /// // Three points in general position: three lines, three crossings.
    /// let set: SampleSet = "0.2 0.3\n0.5 0.9\n0.8 0.4\n".parse().unwrap();
    /// let a = Arrangement::of(&set).unwrap();
    /// assert_eq!((a.counts().lines, a.counts().vertices), (3, 3));
    /// a.validate().unwrap();
    /// // Below the line through the first two points lies one point: the third.
    /// let levels = a.levels();
    /// let levels_of_crossings: Vec<u32> = a.crossings().map(|v| levels.level(v)).collect();
    /// assert_eq!(levels_of_crossings.len(), 3);
    /// ```
    pub fn of(set: &SampleSet) -> Result<Arrangement, Error> {
        Arrangement::build(set, crate::discrepancy::arrangement::DEFAULT_MEMORY_LIMIT, &crate::progress::Quiet)
    }

    /// The arrangement of `set`'s dual lines, refused ([`Error::TooLarge`]) when it would need more
    /// than `memory_limit` bytes or more than is available, reporting each inserted line to
    /// `progress` and stopping when it asks ([`Error::Cancelled`]).
    pub fn build(
        set: &SampleSet,
        memory_limit: usize,
        progress: &dyn crate::progress::Progress,
    ) -> Result<Arrangement, Error> {
        let d = Distinct::new(set.points());
        Arrangement::check_memory(d.len(), memory_limit)?;
        Ok(Arrangement::from_distinct_with_progress(&d, progress)?)
    }

    /// The arrangement of the dual lines of `d`'s points, inserted in their (lexicographic) order, by
    /// increasing slope, so that each line enters at the bottom of the frame; each inserted line is
    /// reported to `progress`, which may stop the construction.
    pub(crate) fn from_distinct_with_progress(
        d: &Distinct,
        progress: &dyn crate::progress::Progress,
    ) -> Result<Arrangement, crate::progress::Cancelled> {
        let (v, e, f) = element_bounds(d.len());
        let mut arrangement = Arrangement::with_capacity(d.len(), v, e, f);
        for (&p, &w) in d.points.iter().zip(&d.weights) {
            arrangement.insert(p, w);
            if !progress.advance(1) {
                return Err(crate::progress::Cancelled);
            }
        }
        Ok(arrangement)
    }

    /// The construction step by step, for teaching and for drawing it: the arrangement of `set`'s
    /// dual lines built as [`Arrangement::build`] builds it (lines in lexicographic order of their
    /// points, so by increasing slope), with, for each inserted line, every half-edge its zone walk
    /// visited. Refused like `build` when too large; each line is reported to `progress`.
    ///
    /// ```
    /// use jaggies::arrangement::{Arrangement, FRAME};
    /// use jaggies::{Point, SampleSet};
    ///
    /// let set = SampleSet::new(vec![Point::new(0.1, 0.2), Point::new(0.5, 0.9), Point::new(0.8, 0.3)]).unwrap();
    /// let c = Arrangement::construction(&set, 1 << 30, &jaggies::Quiet).unwrap();
    /// assert_eq!(c.steps.len(), 3);
    /// // The first line is drawn across the empty frame without a walk.
    /// assert!(c.steps[0].visited.is_empty());
    /// // Each step visited as many half-edges as the arrangement records.
    /// for (step, &visits) in c.steps.iter().zip(c.arrangement.zone_visits()) {
    ///     assert_eq!(step.visited.len(), visits as usize);
    /// }
    /// // The second line crosses the first: its walk meets the first line's edge.
    /// assert!(c.steps[1].visited.iter().any(|v| v.line == 0));
    /// assert!(c.steps[1].visited.iter().any(|v| v.line == FRAME));
    /// ```
    pub fn construction(
        set: &SampleSet,
        memory_limit: usize,
        progress: &dyn crate::progress::Progress,
    ) -> Result<Construction, Error> {
        let d = Distinct::new(set.points());
        Arrangement::check_memory(d.len(), memory_limit)?;
        let (v, e, f) = element_bounds(d.len());
        let mut arrangement = Arrangement::with_capacity(d.len(), v, e, f);
        let mut steps = Vec::with_capacity(d.len());
        for (&p, &w) in d.points.iter().zip(&d.weights) {
            let mut visited = Vec::new();
            arrangement.insert_traced(p, w, &mut visited);
            steps.push(ZoneStep { visited });
            if !progress.advance(1) {
                return Err(Error::Cancelled);
            }
        }
        Ok(Construction { arrangement, steps })
    }

    /// An empty arrangement with reserved room.
    pub(crate) fn with_capacity(lines: usize, vertices: usize, edges: usize, faces: usize) -> Arrangement {
        Arrangement {
            dcel: Dcel::default(),
            lines: Vec::with_capacity(lines),
            multiplicity: Vec::with_capacity(lines),
            vertices: Vec::with_capacity(vertices),
            edge_line: Vec::with_capacity(edges),
            left_end: Vec::with_capacity(lines),
            right_end: Vec::with_capacity(lines),
            bottom_frame: HalfEdgeId(0),
            zone_visits: Vec::with_capacity(lines),
            reserve: (vertices, edges, faces),
        }
    }

    /// The level of every crossing (see [`levels`]).
    pub fn levels(&self) -> levels::Levels {
        levels::levels(self)
    }

    /// The vertices that are crossings of dual lines (the others are the frame's ends).
    pub fn crossings(&self) -> impl Iterator<Item = VertexId> + '_ {
        self.dcel.vertices().filter(|v| matches!(self.vertices[v.index()], VertexKind::Crossing(..)))
    }

    /// The subdivision's topology.
    pub fn dcel(&self) -> &Dcel {
        &self.dcel
    }

    /// The primal points of the lines, in insertion order.
    pub fn lines(&self) -> &[Point] {
        &self.lines
    }

    /// The multiplicity of each line (how many samples share its point).
    pub fn multiplicity(&self) -> &[u32] {
        &self.multiplicity
    }

    /// What vertex `v` is.
    pub fn vertex_kind(&self, v: VertexId) -> VertexKind {
        self.vertices[v.index()]
    }

    /// What every vertex is, by index.
    pub fn vertex_kinds(&self) -> &[VertexKind] {
        &self.vertices
    }

    /// The line an edge lies on, or [`FRAME`].
    pub fn edge_line(&self, e: EdgeId) -> u32 {
        self.edge_line[e.index()]
    }

    /// The half-edges the zone walk of each insertion visited.
    pub fn zone_visits(&self) -> &[u32] {
        &self.zone_visits
    }

    /// Bytes held by the arrangement's arrays.
    pub fn heap_bytes(&self) -> usize {
        self.dcel.heap_bytes()
            + self.vertices.capacity() * std::mem::size_of::<VertexKind>()
            + self.edge_line.capacity() * 4
            + self.lines.capacity() * std::mem::size_of::<Point>()
            + (self.multiplicity.capacity()
                + self.left_end.capacity()
                + self.right_end.capacity()
                + self.zone_visits.capacity())
                * 4
    }

    /// The counts of the lines' own subdivision: the frame's `2m` vertices and `2m` edges and the
    /// face outside it are not counted.
    pub fn counts(&self) -> Counts {
        let m = self.lines.len();
        Counts {
            lines: m,
            vertices: self.dcel.vertex_count() - 2 * m,
            edges: self.dcel.edge_count() - 2 * m,
            faces: self.dcel.face_count() - 1,
        }
    }

    /// Which side of the dual line of `r` the vertex `v` is on: `Positive` above, `Negative` below,
    /// `Zero` on it (only crossings can be). The line's own left end counts as above: a zone walk
    /// that comes back to it has gone all around below the line (which happens when the line is
    /// parallel to all others and above them all), and must leave through the frame edge before it.
    #[inline]
    fn side(&self, v: VertexId, r: Point) -> Sign {
        match self.vertices[v.index()] {
            VertexKind::LeftEnd(s) if self.lines[s as usize] == r => Sign::Positive,
            VertexKind::Crossing(a, b) => {
                dual_line_above_vertex(r, self.lines[a as usize], self.lines[b as usize]).reversed()
            }
            VertexKind::RightEnd(s) => Sign::from_ordering(cmp_dual_at_plus_infinity(self.lines[s as usize], r)),
            VertexKind::LeftEnd(s) => Sign::from_ordering(cmp_dual_at_minus_infinity(self.lines[s as usize], r)),
        }
    }

    fn add_vertex(&mut self, kind: VertexKind) -> VertexId {
        self.vertices.push(kind);
        self.dcel.add_vertex()
    }

    fn split_edge(&mut self, h: HalfEdgeId, v: VertexId) -> HalfEdgeId {
        let line = self.edge_line[h.edge().index()];
        self.edge_line.push(line);
        self.dcel.split_edge(h, v)
    }

    fn split_face(&mut self, a: HalfEdgeId, b: HalfEdgeId, line: u32) -> HalfEdgeId {
        self.edge_line.push(line);
        self.dcel.split_face(a, b)
    }

    /// The next forward frame half-edge counter-clockwise after `h` (through the outer face, whose
    /// cycle runs the frame clockwise).
    fn next_on_frame(&self, h: HalfEdgeId) -> HalfEdgeId {
        self.dcel.prev(h.twin()).twin()
    }

    /// Inserts the dual line of `r` (a point not yet inserted) with multiplicity `weight`, by
    /// walking its zone. Returns the number of half-edges the walk visited.
    pub(crate) fn insert(&mut self, r: Point, weight: u32) -> u32 {
        self.insert_traced(r, weight, &mut ())
    }

    /// [`Arrangement::insert`], telling `trace` each half-edge the walk visits, as it is when
    /// visited (before the walk splits it). `()` traces nothing and compiles to the plain walk.
    fn insert_traced(&mut self, r: Point, weight: u32, trace: &mut impl Trace) -> u32 {
        debug_assert!(!self.lines.contains(&r), "coincident lines are inserted once, with a multiplicity");
        let id = self.lines.len() as u32;
        self.lines.push(r);
        self.multiplicity.push(weight);
        if id == 0 {
            // One line across the frame: its two ends, the line's edge, the upper and lower arcs.
            let (dcel, [_, _, lower]) = Dcel::single_chord(self.reserve);
            self.dcel = dcel;
            self.vertices.extend([VertexKind::LeftEnd(0), VertexKind::RightEnd(0)]);
            self.edge_line.extend([0, FRAME, FRAME]);
            self.left_end.push(VertexId(0));
            self.right_end.push(VertexId(1));
            self.bottom_frame = lower;
            self.zone_visits.push(0);
            return 0;
        }

        let entry = self.entry_edge(r);
        let enters_at_bottom = matches!(self.vertices[self.dcel.destination(entry).index()], VertexKind::RightEnd(_));
        let left = self.add_vertex(VertexKind::LeftEnd(id));
        self.left_end.push(left);
        let mut from = self.split_edge(entry, left);
        if enters_at_bottom {
            // The new line is the lowest at −∞: the frame edge leaving its end is the new bottom.
            self.bottom_frame = from;
        }

        // `from` leaves the line's last vertex into the face the line crosses next.
        let mut visits = 0u32;
        loop {
            let mut g = from;
            loop {
                visits += 1;
                trace.visit(self, g);
                let w = self.dcel.destination(g);
                match self.side(w, r) {
                    Sign::Negative => g = self.dcel.next(g),
                    Sign::Zero => {
                        // The line leaves this face through the vertex w.
                        let to = self.dcel.next(g);
                        self.split_face(from, to, id);
                        from = self.wedge_beyond(w, r, &mut visits, trace);
                        break;
                    }
                    Sign::Positive => {
                        // The line leaves this face through the edge g.
                        let line = self.edge_line[g.edge().index()];
                        if line == FRAME {
                            let right = self.add_vertex(VertexKind::RightEnd(id));
                            self.right_end.push(right);
                            let to = self.split_edge(g, right);
                            self.split_face(from, to, id);
                            self.zone_visits.push(visits);
                            return visits;
                        }
                        let crossing = self.add_vertex(VertexKind::Crossing(line, id));
                        let to = self.split_edge(g, crossing);
                        // The half-edge leaving the crossing on the other side of g, before the
                        // face split relinks `to`.
                        let beyond = self.dcel.prev(to).twin();
                        self.split_face(from, to, id);
                        from = beyond;
                        break;
                    }
                }
            }
        }
    }

    /// The frame edge through which the new line `r*` enters: where the ends change from above the
    /// line to below it, counter-clockwise. If there is no such change, every end is on one side:
    /// the line is parallel to all the others and below (or above) all of them, and both its ends go
    /// into the bottom frame edge (the top one).
    fn entry_edge(&self, r: Point) -> HalfEdgeId {
        let start = self.bottom_frame;
        let mut h = start;
        loop {
            if self.side(self.dcel.origin(h), r) == Sign::Positive
                && self.side(self.dcel.destination(h), r) == Sign::Negative
            {
                return h;
            }
            h = self.next_on_frame(h);
            if h == start {
                break;
            }
        }
        if self.side(self.dcel.origin(start), r) == Sign::Positive {
            return start; // below all lines: the bottom frame edge
        }
        // Above all lines: the top frame edge runs from the highest right end to the highest left end.
        loop {
            let ends = (self.vertices[self.dcel.origin(h).index()], self.vertices[self.dcel.destination(h).index()]);
            if matches!(ends, (VertexKind::RightEnd(_), VertexKind::LeftEnd(_))) {
                return h;
            }
            h = self.next_on_frame(h);
        }
    }

    /// At a vertex `w` on the new line `r*`, the outgoing half-edge whose face (on its left) holds
    /// the line's direction towards `+∞`: the half-edge just clockwise of that direction. Around
    /// `w`, forward half-edges point right, at angles increasing with slope, and backward ones left;
    /// so it is the forward one with the largest slope below `r*`'s, or, if none is below, the
    /// backward one with the largest slope. Decided by comparing slopes.
    fn wedge_beyond(&self, w: VertexId, r: Point, visits: &mut u32, trace: &mut impl Trace) -> HalfEdgeId {
        let mut right: Option<(Point, HalfEdgeId)> = None;
        let mut left: Option<(Point, HalfEdgeId)> = None;
        for h in self.dcel.around(w) {
            *visits += 1;
            trace.visit(self, h);
            let s = self.lines[self.edge_line[h.edge().index()] as usize];
            let steeper =
                |best: &Option<(Point, HalfEdgeId)>| best.is_none_or(|(b, _)| cmp_f64(s.x, b.x) == Ordering::Greater);
            if h.is_forward() {
                if cmp_f64(s.x, r.x) == Ordering::Less && steeper(&right) {
                    right = Some((s, h));
                }
            } else if steeper(&left) {
                left = Some((s, h));
            }
        }
        right.or(left).expect("a crossing has incident edges").1
    }

    /// Checks the DCEL's invariants and the arrangement's own: every edge on a line or the frame,
    /// forward halves of line edges pointing towards `+∞` (their destination is to the right along
    /// the line), frame edges joining ends, and vertices on the lines they name.
    pub fn validate(&self) -> Result<(), Invalid> {
        self.dcel.validate()?;
        let bad = |m: String| Err(Invalid(m));
        if self.vertices.len() != self.dcel.vertex_count() || self.edge_line.len() != self.dcel.edge_count() {
            return bad("label arrays disagree with the DCEL".into());
        }
        for e in 0..self.dcel.edge_count() {
            let h = EdgeId(e as u32).forward();
            let (a, b) = (self.vertices[self.dcel.origin(h).index()], self.vertices[self.dcel.destination(h).index()]);
            let line = self.edge_line[e];
            if line == FRAME {
                let is_end = |k: VertexKind| !matches!(k, VertexKind::Crossing(..));
                if !is_end(a) || !is_end(b) {
                    return bad(format!("frame edge {e} touches a crossing"));
                }
                continue;
            }
            let on = |k: VertexKind| match k {
                VertexKind::Crossing(x, y) => {
                    x == line || y == line || {
                        // A third line through the crossing: the vertex lies on it exactly.
                        let (p, q) = (self.lines[x as usize], self.lines[y as usize]);
                        dual_line_above_vertex(self.lines[line as usize], p, q) == Sign::Zero
                    }
                }
                VertexKind::LeftEnd(s) | VertexKind::RightEnd(s) => s == line,
            };
            if !on(a) || !on(b) {
                return bad(format!("edge {e} on line {line} has an endpoint off the line"));
            }
            // Forward: from left to right along the line.
            let rightward = match (a, b) {
                (VertexKind::LeftEnd(_), _) | (_, VertexKind::RightEnd(_)) => true,
                (VertexKind::RightEnd(_), _) | (_, VertexKind::LeftEnd(_)) => false,
                (VertexKind::Crossing(..), VertexKind::Crossing(..)) => {
                    self.crossing_order_along(line, a, b) == Ordering::Less
                }
            };
            if !rightward {
                return bad(format!("edge {e}: its forward half does not point towards +∞"));
            }
        }
        Ok(())
    }

    /// The order of two crossings on `line` by `x`, exactly: crossings of `p*` with `q*` and `s*` are
    /// at the slopes of the primal lines `pq` and `ps`, compared by an orientation.
    fn crossing_order_along(&self, line: u32, a: VertexKind, b: VertexKind) -> Ordering {
        let other = |k: VertexKind| match k {
            // A defining line other than `line` (any one, if `line` is a third line through it).
            VertexKind::Crossing(x, y) => {
                if x == line {
                    y
                } else {
                    x
                }
            }
            _ => unreachable!("crossings only"),
        };
        let p = self.lines[line as usize];
        let (q, s) = (self.lines[other(a) as usize], self.lines[other(b) as usize]);
        // Slopes of pq and ps, both folded towards increasing x: the pencil order around p.
        let (hq, hs) = (crate::predicates::pencil_half(p, q), crate::predicates::pencil_half(p, s));
        crate::predicates::cmp_pencil_direction(p, q, hq, s, hs)
    }
}
