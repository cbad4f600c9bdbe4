//! What inputs and outputs share (name, description, enabled, range, lock-range, terms),
//! borrowed from either, so that readers and writers handle it once.

use crate::prelude::*;

use fractrack_fuzzy::{InputVariable, OutputVariable, Term};

/// The shared fields of a variable, to write.
pub(crate) struct Shared<'v> {
    pub name: &'v str,
    pub description: &'v str,
    pub enabled: bool,
    pub min: f64,
    pub max: f64,
    pub lock_range: bool,
    pub terms: &'v [Term],
}

/// The shared fields of a variable, to read into.
pub(crate) struct SharedMut<'v> {
    pub description: &'v mut String,
    pub enabled: &'v mut bool,
    pub min: &'v mut f64,
    pub max: &'v mut f64,
    pub lock_range: &'v mut bool,
    pub terms: &'v mut Vec<Term>,
}

macro_rules! shared {
    ($variable:ty) => {
        impl<'v> From<&'v $variable> for Shared<'v> {
            fn from(v: &'v $variable) -> Self {
                Shared {
                    name: &v.name,
                    description: &v.description,
                    enabled: v.enabled,
                    min: v.min,
                    max: v.max,
                    lock_range: v.lock_range,
                    terms: &v.terms,
                }
            }
        }

        impl<'v> From<&'v mut $variable> for SharedMut<'v> {
            fn from(v: &'v mut $variable) -> Self {
                SharedMut {
                    description: &mut v.description,
                    enabled: &mut v.enabled,
                    min: &mut v.min,
                    max: &mut v.max,
                    lock_range: &mut v.lock_range,
                    terms: &mut v.terms,
                }
            }
        }
    };
}

shared!(InputVariable);
shared!(OutputVariable);
