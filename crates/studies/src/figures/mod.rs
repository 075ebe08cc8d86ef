//! Figures, each drawn once through [`painter::Painter`] and rendered as SVG ([`svg::Svg`]) or PNG
//! ([`canvas::Canvas`]): a pattern in the pixel with its worst half-plane ([`pattern`]), discrepancy
//! against n on log-log axes ([`loglog`]), the dual arrangement by level ([`arrangement`]).

pub mod arrangement;
pub mod canvas;
pub mod loglog;
pub mod painter;
pub mod pattern;
pub mod spectrum;
pub mod svg;
