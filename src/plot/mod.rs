//! The plot engine: pure, no terminal needed. `canvas` rasterizes curves, contours, marks;
//! `figure` lays out panels with axes, ticks, titles and a legend; `ticks` picks round tick
//! values. The catalog of plots the tool offers lives in `crate::plots`.

pub mod ascii;
pub mod canvas;
pub mod figure;
pub mod ticks;

pub use canvas::{Mode, Style};
pub use figure::{Frame, Layer, Panel, Plot, Rendered, render};
