//! A doubly-connected edge list: the topology of a planar subdivision, and nothing else.
//!
//! # Design note
//!
//! *What.* Vertices, half-edges and faces with typed `u32` handles. Each half-edge has an origin, a
//! twin (the opposite half-edge of the same edge), an incident face (the face on its left), and the
//! next and previous half-edges around that face (counter-clockwise for bounded faces). Coordinates
//! live elsewhere ([`super::Arrangement`]); this module never looks at geometry.
//!
//! *Conventions.* Half-edges come in pairs `2e, 2e + 1` (edge `e`), so `twin(h) = h ^ 1`. The even
//! half-edge of an edge is its *forward* half: the arrangement keeps it pointing toward the `+∞`
//! end of the edge's line (and counter-clockwise along the frame); splitting an edge keeps forward
//! halves forward, so that the direction of a half-edge is known from its handle.
//!
//! *Operations.* `Dcel::split_edge` inserts a vertex into an edge; `Dcel::split_face` joins two
//! vertices of one face by a new edge, making a new face. Both are `O(1)` but for relabelling the
//! new face, which walks its boundary. [`Dcel::validate`] checks every invariant, including Euler's
//! relation, and the tests run it after each mutation on small inputs.
//!
//! *Reference.* de Berg, Cheong, van Kreveld, Overmars, *Computational Geometry*, 3rd ed., §2.2; the
//! handle style follows `spade`'s DCEL.

use std::fmt;

macro_rules! handle {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(pub(crate) u32);

        impl $name {
            /// The position of the element in the DCEL's arrays (stable: elements are never removed).
            #[inline]
            pub fn index(self) -> usize {
                self.0 as usize
            }
        }
    };
}

handle!(
    /// A vertex.
    VertexId
);
handle!(
    /// A half-edge; `twin` is the other half of its edge.
    HalfEdgeId
);
handle!(
    /// A face.
    FaceId
);
handle!(
    /// An edge: the pair of half-edges `2e` (forward) and `2e + 1`.
    EdgeId
);

impl HalfEdgeId {
    #[inline]
    /// The other half of the same edge, running the other way.
    pub fn twin(self) -> HalfEdgeId {
        HalfEdgeId(self.0 ^ 1)
    }

    /// Whether this is the forward half of its edge.
    #[inline]
    pub fn is_forward(self) -> bool {
        self.0 & 1 == 0
    }

    #[inline]
    /// The edge this half belongs to.
    pub fn edge(self) -> EdgeId {
        EdgeId(self.0 >> 1)
    }
}

impl EdgeId {
    #[inline]
    /// The edge's forward half (for line edges, the one pointing towards `x = +∞`).
    pub fn forward(self) -> HalfEdgeId {
        HalfEdgeId(self.0 << 1)
    }
}

const NONE: u32 = u32::MAX;

/// One half-edge's links.
#[derive(Clone, Copy, Debug)]
#[repr(C)]
struct HalfEdge {
    origin: VertexId,
    next: HalfEdgeId,
    prev: HalfEdgeId,
    face: FaceId,
}

/// Both halves of an edge in 32 aligned bytes: a half-edge, its twin (hence its destination) and
/// their links share one cache line. Walks through a large arrangement are bound by memory
/// latency, and this layout measured about twice as fast as one array per field.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(32))]
struct EdgeRecord([HalfEdge; 2]);

const UNLINKED: HalfEdge =
    HalfEdge { origin: VertexId(NONE), next: HalfEdgeId(NONE), prev: HalfEdgeId(NONE), face: FaceId(NONE) };

/// The topology of a connected planar subdivision.
#[derive(Clone, Debug, Default)]
pub struct Dcel {
    /// One outgoing half-edge per vertex.
    vertex_out: Vec<HalfEdgeId>,
    edges: Vec<EdgeRecord>,
    /// One half-edge on the boundary of each face.
    face_edge: Vec<HalfEdgeId>,
}

/// A violated invariant, found by [`Dcel::validate`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Invalid(
    /// What is wrong.
    pub String,
);

impl fmt::Display for Invalid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid DCEL: {}", self.0)
    }
}

/// A borrowed half-edge, for navigation: `dcel.half_edge(h).next().twin().origin()`.
#[derive(Clone, Copy)]
pub struct HalfEdgeRef<'a> {
    dcel: &'a Dcel,
    /// The half-edge.
    pub id: HalfEdgeId,
}

impl<'a> HalfEdgeRef<'a> {
    /// The next half-edge around the same face (counter-clockwise).
    pub fn next(self) -> HalfEdgeRef<'a> {
        self.dcel.half_edge(self.dcel.next(self.id))
    }
    /// The previous half-edge around the same face.
    pub fn prev(self) -> HalfEdgeRef<'a> {
        self.dcel.half_edge(self.dcel.prev(self.id))
    }
    /// The twin half-edge.
    pub fn twin(self) -> HalfEdgeRef<'a> {
        self.dcel.half_edge(self.id.twin())
    }
    /// The vertex it leaves.
    pub fn origin(self) -> VertexId {
        self.dcel.origin(self.id)
    }
    /// The vertex it reaches.
    pub fn destination(self) -> VertexId {
        self.dcel.destination(self.id)
    }
    /// The face on its left.
    pub fn face(self) -> FaceId {
        self.dcel.face(self.id)
    }
}

impl Dcel {
    /// An empty subdivision, with room for the given numbers of elements.
    pub(crate) fn with_capacity(vertices: usize, edges: usize, faces: usize) -> Dcel {
        Dcel {
            vertex_out: Vec::with_capacity(vertices),
            edges: Vec::with_capacity(edges),
            face_edge: Vec::with_capacity(faces),
        }
    }

    /// Every vertex.
    pub fn vertices(&self) -> impl Iterator<Item = VertexId> {
        (0..self.vertex_out.len() as u32).map(VertexId)
    }

    /// Every edge.
    pub fn edges(&self) -> impl Iterator<Item = EdgeId> {
        (0..self.edges.len() as u32).map(EdgeId)
    }

    /// Every face.
    pub fn faces(&self) -> impl Iterator<Item = FaceId> {
        (0..self.face_edge.len() as u32).map(FaceId)
    }

    /// The number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.vertex_out.len()
    }

    /// The number of edges (each of two half-edges).
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// The number of half-edges.
    pub fn half_edge_count(&self) -> usize {
        2 * self.edges.len()
    }

    /// The number of faces.
    pub fn face_count(&self) -> usize {
        self.face_edge.len()
    }

    /// Bytes held by the arrays (their capacities).
    pub fn heap_bytes(&self) -> usize {
        4 * (self.vertex_out.capacity() + self.face_edge.capacity())
            + std::mem::size_of::<EdgeRecord>() * self.edges.capacity()
    }

    /// The bytes a subdivision with these numbers of elements holds.
    pub fn bytes_for(vertices: usize, edges: usize, faces: usize) -> usize {
        4 * (vertices + faces) + std::mem::size_of::<EdgeRecord>() * edges
    }

    #[inline]
    fn he(&self, h: HalfEdgeId) -> &HalfEdge {
        &self.edges[(h.0 >> 1) as usize].0[(h.0 & 1) as usize]
    }

    #[inline]
    fn he_mut(&mut self, h: HalfEdgeId) -> &mut HalfEdge {
        &mut self.edges[(h.0 >> 1) as usize].0[(h.0 & 1) as usize]
    }

    /// A new edge `a → b` (forward half), linked to nothing yet.
    fn push_edge(&mut self, a: VertexId, b: VertexId, faces: [FaceId; 2]) -> HalfEdgeId {
        let h = HalfEdgeId(2 * self.edges.len() as u32);
        let mut record = EdgeRecord([UNLINKED; 2]);
        record.0[0].origin = a;
        record.0[1].origin = b;
        record.0[0].face = faces[0];
        record.0[1].face = faces[1];
        self.edges.push(record);
        h
    }

    #[inline]
    /// A navigable view of a half-edge.
    pub fn half_edge(&self, h: HalfEdgeId) -> HalfEdgeRef<'_> {
        HalfEdgeRef { dcel: self, id: h }
    }

    #[inline]
    /// The vertex `h` leaves.
    pub fn origin(&self, h: HalfEdgeId) -> VertexId {
        self.he(h).origin
    }

    #[inline]
    /// The vertex `h` reaches.
    pub fn destination(&self, h: HalfEdgeId) -> VertexId {
        self.he(h.twin()).origin
    }

    #[inline]
    /// The half-edge after `h` around its face.
    pub fn next(&self, h: HalfEdgeId) -> HalfEdgeId {
        self.he(h).next
    }

    #[inline]
    /// The half-edge before `h` around its face.
    pub fn prev(&self, h: HalfEdgeId) -> HalfEdgeId {
        self.he(h).prev
    }

    #[inline]
    /// The face left of `h`.
    pub fn face(&self, h: HalfEdgeId) -> FaceId {
        self.he(h).face
    }

    #[inline]
    /// A half-edge leaving `v`.
    pub fn outgoing(&self, v: VertexId) -> HalfEdgeId {
        self.vertex_out[v.index()]
    }

    #[inline]
    /// A half-edge of `f`'s boundary.
    pub fn face_edge(&self, f: FaceId) -> HalfEdgeId {
        self.face_edge[f.index()]
    }

    /// The next outgoing half-edge counter-clockwise around `origin(h)`.
    #[inline]
    pub fn rotate_ccw(&self, h: HalfEdgeId) -> HalfEdgeId {
        self.prev(h).twin()
    }

    /// The outgoing half-edges of `v`, counter-clockwise from [`Dcel::outgoing`].
    pub fn around(&self, v: VertexId) -> impl Iterator<Item = HalfEdgeId> + '_ {
        let first = self.outgoing(v);
        let mut current = Some(first);
        std::iter::from_fn(move || {
            let h = current?;
            let next = self.rotate_ccw(h);
            current = if next == first { None } else { Some(next) };
            Some(h)
        })
    }

    /// The half-edges of the boundary of `f`, in order from [`Dcel::face_edge`].
    pub fn boundary(&self, f: FaceId) -> impl Iterator<Item = HalfEdgeId> + '_ {
        let first = self.face_edge(f);
        let mut current = Some(first);
        std::iter::from_fn(move || {
            let h = current?;
            let next = self.next(h);
            current = if next == first { None } else { Some(next) };
            Some(h)
        })
    }

    pub(crate) fn add_vertex(&mut self) -> VertexId {
        self.vertex_out.push(HalfEdgeId(NONE));
        VertexId(self.vertex_out.len() as u32 - 1)
    }

    fn add_face(&mut self, h: HalfEdgeId) -> FaceId {
        self.face_edge.push(h);
        FaceId(self.face_edge.len() as u32 - 1)
    }

    /// A new edge from `a` to `b` (forward half `a → b`), linked to nothing: the caller sets `next`,
    /// `prev` and `face` of both halves. For building the initial subdivision.
    fn add_edge_raw(&mut self, a: VertexId, b: VertexId) -> HalfEdgeId {
        let h = self.push_edge(a, b, [FaceId(NONE); 2]);
        if self.vertex_out[a.index()].0 == NONE {
            self.vertex_out[a.index()] = h;
        }
        if self.vertex_out[b.index()].0 == NONE {
            self.vertex_out[b.index()] = h.twin();
        }
        h
    }

    #[inline]
    fn link(&mut self, h: HalfEdgeId, next: HalfEdgeId) {
        self.he_mut(h).next = next;
        self.he_mut(next).prev = h;
    }

    /// The subdivision of a single line across a circle: two vertices `left` and `right` on the
    /// circle, the line's edge `left → right` (forward), and the two arcs of the circle, forward
    /// counter-clockwise: `right → left` over the top and `left → right` under the bottom. Faces:
    /// above the line, below it, and outside the circle. Returns `(line edge, upper arc, lower arc)`
    /// as forward half-edges. The arrays get room for `capacity = (vertices, edges, faces)`.
    pub(crate) fn single_chord(capacity: (usize, usize, usize)) -> (Dcel, [HalfEdgeId; 3]) {
        let mut d = Dcel::with_capacity(capacity.0.max(2), capacity.1.max(3), capacity.2.max(3));
        let left = d.add_vertex();
        let right = d.add_vertex();
        let chord = d.add_edge_raw(left, right);
        let upper = d.add_edge_raw(right, left);
        let lower = d.add_edge_raw(left, right);
        // Above: chord (left → right), then the upper arc back (right → left).
        d.link(chord, upper);
        d.link(upper, chord);
        // Below: the chord backwards (right → left), then the lower arc (left → right).
        d.link(chord.twin(), lower);
        d.link(lower, chord.twin());
        // Outside: the arcs clockwise.
        d.link(upper.twin(), lower.twin());
        d.link(lower.twin(), upper.twin());
        let above = d.add_face(chord);
        let below = d.add_face(chord.twin());
        let outside = d.add_face(upper.twin());
        for (h, f) in [
            (chord, above),
            (upper, above),
            (chord.twin(), below),
            (lower, below),
            (upper.twin(), outside),
            (lower.twin(), outside),
        ] {
            d.he_mut(h).face = f;
        }
        (d, [chord, upper, lower])
    }

    /// Splits the edge of `h` at a new vertex `v`: `h = a → b` becomes `a → v, v → b`, and its twin
    /// `b → v, v → a`, each half staying in its face, forward halves staying forward. Returns the
    /// half-edge `v → b` (in `h`'s face); `a → v` is its `prev`.
    pub(crate) fn split_edge(&mut self, h: HalfEdgeId, v: VertexId) -> HalfEdgeId {
        // Work on the forward half f = x → y; the new edge takes the part v → y.
        let f = if h.is_forward() { h } else { h.twin() };
        let t = f.twin();
        let (y, f_next, t_prev) = (self.destination(f), self.next(f), self.prev(t));
        let n = self.push_edge(v, y, [self.face(f), self.face(t)]); // forward: v → y
                                                                    // t = y → x becomes v → x; n.twin() = y → v comes before it.
        self.he_mut(t).origin = v;
        self.link(f, n);
        self.link(n, f_next);
        self.link(t_prev, n.twin());
        self.link(n.twin(), t);
        if self.vertex_out[y.index()] == t {
            self.vertex_out[y.index()] = n.twin();
        }
        self.vertex_out[v.index()] = n;
        // The half of h's direction that leaves v.
        if h.is_forward() {
            n
        } else {
            t
        }
    }

    /// Joins `origin(a)` and `origin(b)`, two distinct vertices on the boundary of one face, by a new
    /// edge whose forward half runs `origin(a) → origin(b)`. The face is cut in two: the side of `a`
    /// (the backward half of the new edge, `a`, …, `prev(b)`) becomes a new face, and the old face
    /// keeps the side of `b`. Returns the forward half. Costs the length of `a`'s side, which a zone
    /// walk has just traversed (it is in cache).
    pub(crate) fn split_face(&mut self, a: HalfEdgeId, b: HalfEdgeId) -> HalfEdgeId {
        debug_assert_eq!(self.face(a), self.face(b), "split_face needs two half-edges of one face");
        debug_assert_ne!(self.origin(a), self.origin(b));
        let (u, w) = (self.origin(a), self.origin(b));
        let (a_prev, b_prev) = (self.prev(a), self.prev(b));
        let old = self.face(a);
        let n = self.push_edge(u, w, [old, old]);
        self.link(a_prev, n);
        self.link(n, b);
        self.link(b_prev, n.twin());
        self.link(n.twin(), a);
        let new = self.add_face(n.twin());
        let mut h = n.twin();
        loop {
            self.he_mut(h).face = new;
            h = self.next(h);
            if h == n.twin() {
                break;
            }
        }
        self.face_edge[old.index()] = n;
        n
    }

    /// Checks every invariant: pointers in range, `next`/`prev` inverse, `next` starts where the
    /// half-edge ends, faces constant along cycles and each cycle registered once, vertex handles
    /// consistent with rotations, and Euler's relation `V − E + F = 2` for a connected subdivision.
    pub fn validate(&self) -> Result<(), Invalid> {
        let bad = |m: String| Err(Invalid(m));
        let halves = self.half_edge_count();
        for i in 0..halves {
            let h = HalfEdgeId(i as u32);
            let (n, p, o, f) = (self.next(h), self.prev(h), self.origin(h), self.face(h));
            if n.index() >= halves || p.index() >= halves {
                return bad(format!("{h:?}: next/prev out of range"));
            }
            if o.index() >= self.vertex_count() || f.index() >= self.face_count() {
                return bad(format!("{h:?}: origin/face out of range"));
            }
            if self.prev(n) != h || self.next(p) != h {
                return bad(format!("{h:?}: next and prev are not inverse"));
            }
            if self.origin(n) != self.destination(h) {
                return bad(format!("{h:?}: next does not start where it ends"));
            }
            if self.face(n) != f {
                return bad(format!("{h:?}: face changes along the cycle"));
            }
            if self.origin(h.twin()) == o {
                return bad(format!("{h:?}: a loop (twin has the same origin)"));
            }
        }
        // Each face's cycle: registered half-edge belongs to it, and the cycles partition the halves.
        let mut seen = vec![false; halves];
        for fi in 0..self.face_count() {
            let f = FaceId(fi as u32);
            let start = self.face_edge(f);
            if self.face(start) != f {
                return bad(format!("{f:?}: registered half-edge has another face"));
            }
            for h in self.boundary(f) {
                if seen[h.index()] {
                    return bad(format!("{h:?}: on two face cycles"));
                }
                seen[h.index()] = true;
            }
        }
        if let Some(i) = seen.iter().position(|s| !s) {
            return bad(format!("half-edge {i} is on no registered face cycle"));
        }
        // Rotations around vertices cover every outgoing half-edge exactly once.
        let mut degree_sum = 0;
        for vi in 0..self.vertex_count() {
            let v = VertexId(vi as u32);
            let out = self.outgoing(v);
            if out.0 == NONE || self.origin(out) != v {
                return bad(format!("{v:?}: outgoing half-edge does not start at it"));
            }
            let mut k = 0;
            for h in self.around(v) {
                if self.origin(h) != v {
                    return bad(format!("{v:?}: rotation leaves the vertex"));
                }
                k += 1;
                if k > halves {
                    return bad(format!("{v:?}: rotation does not close"));
                }
            }
            degree_sum += k;
        }
        if degree_sum != halves {
            return bad(format!("rotations cover {degree_sum} of {halves} half-edges"));
        }
        let euler = self.vertex_count() as i64 - self.edge_count() as i64 + self.face_count() as i64;
        if euler != 2 {
            return bad(format!(
                "Euler: V − E + F = {} − {} + {} = {euler}, not 2",
                self.vertex_count(),
                self.edge_count(),
                self.face_count()
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chord_splits_and_stays_valid() {
        let (mut d, [chord, upper, _lower]) = Dcel::single_chord((0, 0, 0));
        d.validate().unwrap();
        assert_eq!((d.vertex_count(), d.edge_count(), d.face_count()), (2, 3, 3));
        // Split the chord in the middle, then join the new vertex to a new vertex on the upper arc.
        let mid = d.add_vertex();
        let mid_right = d.split_edge(chord, mid);
        d.validate().unwrap();
        assert_eq!(d.origin(mid_right), mid);
        assert!(mid_right.is_forward());
        let top = d.add_vertex();
        let top_left = d.split_edge(upper, top);
        d.validate().unwrap();
        // mid → top across the upper face.
        let up = d.split_face(mid_right, top_left);
        d.validate().unwrap();
        assert_eq!(d.origin(up), mid);
        assert_eq!(d.destination(up), top);
        assert_eq!((d.vertex_count(), d.edge_count(), d.face_count()), (4, 6, 4));
        // Splitting a backward half keeps forward halves forward.
        let other = d.add_vertex();
        let h = d.split_edge(up.twin(), other);
        d.validate().unwrap();
        assert_eq!(d.origin(h), other);
        assert_eq!(d.destination(h), mid);
        assert!(!h.is_forward());
    }

    #[test]
    fn validate_catches_broken_links() {
        let (mut d, [chord, upper, _]) = Dcel::single_chord((0, 0, 0));
        d.he_mut(chord).next = chord.twin();
        assert!(d.validate().is_err());
        let (mut d, _) = Dcel::single_chord((0, 0, 0));
        d.he_mut(upper).face = FaceId(2);
        assert!(d.validate().is_err());
    }
}
