//! What the drawing functions share: the result of a drawing step ([`Drawn`]) and the chart
//! a panel's lines are drawn on ([`Chart`]), generic over the backend (SVG or bitmap).

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

pub(crate) type Drawn = Result<(), String>;

pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
