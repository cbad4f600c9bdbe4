//! MATLAB's membership-function types, fuzzylite's classes and how their parameter orders
//! differ: one table for the reader and the writer. (`function [formula]`, fuzzylite's
//! extension, has a formula, not parameters, and is handled apart.)

/// How MATLAB's parameters map to fuzzylite's (the map is its own inverse but for `Bell`).
#[derive(Clone, Copy)]
enum Order {
    /// the same order
    Same,
    /// the first two swapped: `gaussmf [σ c]`, `sigmf [a c]` (slope, inflection), …
    SwapFirst,
    /// swapped in pairs: `gauss2mf [σ1 c1 σ2 c2]`
    SwapPairs,
    /// `gbellmf [a b c]` (width, slope, centre) is fuzzylite's `Bell c a b`
    Bell,
}

/// A membership-function type.
pub(super) struct Type {
    /// MATLAB's (or fuzzylite's FIS) name, `trimf`
    pub matlab: &'static str,
    /// fuzzylite's class, `Triangle`
    pub class: &'static str,
    order: Order,
    /// the number of parameters of MATLAB's own types (old MATLAB files pad with zeros)
    pub count: Option<usize>,
}

const fn t(matlab: &'static str, class: &'static str, order: Order, count: usize) -> Type {
    Type {
        matlab,
        class,
        order,
        count: if count == 0 { None } else { Some(count) },
    }
}

const TYPES: [Type; 20] = [
    t("trimf", "Triangle", Order::Same, 3),
    t("trapmf", "Trapezoid", Order::Same, 4),
    t("gaussmf", "Gaussian", Order::SwapFirst, 2),
    t("gauss2mf", "GaussianProduct", Order::SwapPairs, 4),
    t("gbellmf", "Bell", Order::Bell, 3),
    t("sigmf", "Sigmoid", Order::SwapFirst, 2),
    t("dsigmf", "SigmoidDifference", Order::SwapFirst, 4),
    t("psigmf", "SigmoidProduct", Order::SwapFirst, 4),
    t("smf", "SShape", Order::Same, 2),
    t("zmf", "ZShape", Order::Same, 2),
    t("pimf", "PiShape", Order::Same, 4),
    t("constant", "Constant", Order::Same, 1),
    t("linear", "Linear", Order::Same, 0),
    t("rampmf", "Ramp", Order::Same, 0),
    t("rectmf", "Rectangle", Order::Same, 0),
    t("spikemf", "Spike", Order::Same, 0),
    t("cosinemf", "Cosine", Order::Same, 0),
    t("concavemf", "Concave", Order::Same, 0),
    t("binarymf", "Binary", Order::Same, 0),
    t("discretemf", "Discrete", Order::Same, 0),
];

/// What the reader expects where a type is unknown.
pub(super) const EXPECTED: &str = "a membership function type (trimf, trapmf, gaussmf, \
     gauss2mf, gbellmf, sigmf, dsigmf, psigmf, smf, zmf, pimf, constant, linear, rampmf, \
     rectmf, spikemf, cosinemf, concavemf, binarymf, discretemf, function)";

/// The type of MATLAB name `name`.
pub(super) fn by_matlab(name: &str) -> Option<&'static Type> {
    TYPES.iter().find(|t| t.matlab == name)
}

/// The type of fuzzylite class `class`.
pub(super) fn by_class(class: &str) -> Option<&'static Type> {
    TYPES.iter().find(|t| t.class == class)
}

fn swap(p: &mut [f64], i: usize, j: usize) {
    if i < p.len() && j < p.len() {
        p.swap(i, j);
    }
}

impl Type {
    /// MATLAB's order → fuzzylite's, in place (a trailing height stays last).
    pub fn to_fuzzylite(&self, p: &mut [f64]) {
        match self.order {
            Order::Bell if p.len() >= 3 => p[..3].rotate_right(1),
            _ => self.swaps(p),
        }
    }

    /// fuzzylite's order → MATLAB's, in place.
    pub fn to_matlab(&self, p: &mut [f64]) {
        match self.order {
            Order::Bell if p.len() >= 3 => p[..3].rotate_left(1),
            _ => self.swaps(p),
        }
    }

    fn swaps(&self, p: &mut [f64]) {
        match self.order {
            Order::SwapFirst => swap(p, 0, 1),
            Order::SwapPairs => {
                swap(p, 0, 1);
                swap(p, 2, 3);
            }
            Order::Same | Order::Bell => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_type_maps_both_ways() {
        for t in &TYPES {
            assert_eq!(by_matlab(t.matlab).map(|u| u.class), Some(t.class));
            assert_eq!(by_class(t.class).map(|u| u.matlab), Some(t.matlab));
            assert!(EXPECTED.contains(t.matlab));
            let mut p = [1.0, 2.0, 3.0, 4.0, 5.0];
            t.to_fuzzylite(&mut p);
            t.to_matlab(&mut p);
            assert_eq!(p, [1.0, 2.0, 3.0, 4.0, 5.0], "{}", t.matlab);
        }
        let mut bell = [0.5, 2.0, 7.0];
        by_matlab("gbellmf").unwrap().to_fuzzylite(&mut bell);
        assert_eq!(bell, [7.0, 0.5, 2.0]);
    }
}
