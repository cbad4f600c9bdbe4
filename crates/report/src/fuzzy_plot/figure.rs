//! What a picture of a fuzzy system is: which picture, its title, caption and SVG, and its
//! files.

use std::path::PathBuf;

/// Which picture of a system.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FuzzyFigureKind {
    /// the terms of input variable `index`
    Input {
        /// input index in the engine
        index: usize,
    },
    /// the terms of output variable `index`
    Output {
        /// output index in the engine
        index: usize,
    },
    /// output `output` over inputs `x` (horizontal) and `y` (vertical)
    Surface {
        /// input on the horizontal axis
        x: usize,
        /// input on the vertical axis
        y: usize,
        /// the output drawn
        output: usize,
    },
}

/// One picture of a fuzzy system, drawn as SVG.
#[derive(Debug, Clone, PartialEq)]
pub struct FuzzyFigure {
    /// which picture
    pub kind: FuzzyFigureKind,
    /// the figure's name, `<system>-mf-<variable>` or `<system>-surface-<output>-<x>-<y>`
    pub name: String,
    /// its file stem: the name, or (a name unfit for a file, or too long) derived from it,
    /// unique among the system's figures ([`fractrack_results::name::file_stems`])
    pub stem: String,
    /// the figure's title (drawn in the figure)
    pub title: String,
    /// what the figure shows in numbers (grid, held inputs, saturation), for a caption
    pub caption: String,
    /// the SVG document
    pub svg: String,
}

/// The files of one fuzzy figure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FuzzyFigureFiles {
    /// the figure's name
    pub name: String,
    /// file stem
    pub stem: String,
    /// the SVG file
    pub svg: PathBuf,
    /// the PNG file, if PNGs were asked for
    pub png: Option<PathBuf>,
}
