//! The published numbers of the paper's Tables 2 to 5 (IBM 360/44, double precision), to
//! print beside ours. Times are CPU seconds for the FTM computation only.

use serde::Serialize;

/// One row of Table 2 (single blade).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Table2Row {
    pub method: &'static str,
    /// The method of this program that stands for it.
    pub ours: &'static str,
    /// Exponents as printed: (damping, frequency) of the lag pair, then the flap pair.
    pub exponents: [(f64, f64); 2],
    pub rel_error: Option<[f64; 2]>,
    pub figures: Option<[u32; 2]>,
    pub modulus_error: Option<[f64; 2]>,
    pub npass_seconds: Option<f64>,
    pub single_seconds: Option<f64>,
}

pub const TABLE2: &[Table2Row] = &[
    Table2Row {
        method: "Bulirsch-Stoer O(h^8) (reference)",
        ours: "drebs8",
        exponents: [(-0.003531, 0.389068), (-0.308186, 0.107021)],
        rel_error: None,
        figures: None,
        modulus_error: None,
        npass_seconds: None,
        single_seconds: None,
    },
    Table2Row {
        method: "Runge-Kutta-Gill O(h^4)",
        ours: "rkgill",
        exponents: [(-0.003519, 0.388323), (-0.308026, 0.106284)],
        rel_error: Some([0.0034, 0.00052]),
        figures: Some([3, 3]),
        modulus_error: Some([0.00075, 0.00039]),
        npass_seconds: Some(36.0),
        single_seconds: Some(17.0),
    },
    Table2Row {
        method: "Runge-Kutta-Fehlberg O(h^4)",
        ours: "rkf45",
        exponents: [(-0.003519, 0.388323), (-0.308026, 0.106284)],
        rel_error: Some([0.0034, 0.00052]),
        figures: Some([3, 3]),
        modulus_error: Some([0.00075, 0.00039]),
        npass_seconds: Some(36.0),
        single_seconds: Some(17.0),
    },
    Table2Row {
        method: "Hamming O(h^4)",
        ours: "hamming",
        exponents: [(-0.003519, 0.388323), (-0.308026, 0.106284)],
        rel_error: Some([0.0034, 0.00052]),
        figures: Some([3, 3]),
        modulus_error: Some([0.00075, 0.00039]),
        npass_seconds: Some(17.0),
        single_seconds: Some(7.0),
    },
    Table2Row {
        method: "Bulirsch-Stoer O(h^4)",
        ours: "drebs4",
        exponents: [(-0.003519, 0.389037), (-0.308611, 0.107318)],
        rel_error: Some([0.0034, 0.0014]),
        figures: Some([3, 3]),
        modulus_error: Some([0.00003, 0.00050]),
        npass_seconds: Some(442.0),
        single_seconds: Some(293.0),
    },
    Table2Row {
        method: "Gear",
        ours: "gear",
        exponents: [(-0.003516, 0.389381), (-0.308968, 0.107751)],
        rel_error: Some([0.0042, 0.0025]),
        figures: Some([3, 3]),
        modulus_error: Some([0.00031, 0.00098]),
        npass_seconds: Some(89.0),
        single_seconds: Some(54.0),
    },
    Table2Row {
        method: "Gordon-Shampine",
        ours: "shampine-gordon",
        exponents: [(-0.003519, 0.388323), (-0.308026, 0.107284)],
        rel_error: Some([0.0034, 0.00052]),
        figures: Some([3, 3]),
        modulus_error: Some([0.00075, 0.00039]),
        npass_seconds: Some(27.0),
        single_seconds: Some(16.0),
    },
];

/// Tables 3 and 5: (blades, N-pass full, N-pass sparse, single full, single sparse,
/// ratio full, ratio sparse); `None` where the paper prints "no appreciable sparseness".
pub type TimeRow = (usize, f64, Option<f64>, f64, Option<f64>, f64, Option<f64>);

/// Table 3: Hamming, from the computer.
pub const TABLE3: &[TimeRow] = &[
    (1, 17.0, None, 7.0, None, 0.412, None),
    (3, 168.0, Some(152.0), 54.0, Some(40.0), 0.322, Some(0.263)),
    (4, 317.0, Some(281.0), 98.0, Some(66.0), 0.310, Some(0.235)),
    (5, 551.0, Some(482.0), 160.0, Some(99.0), 0.291, Some(0.205)),
];

/// Table 5: Hamming, from the analysis (eqs. 12, 13).
pub const TABLE5: &[TimeRow] = &[
    (1, 10.32, None, 3.20, None, 0.310, None),
    (3, 126.65, Some(121.86), 30.33, Some(20.98), 0.240, Some(0.172)),
    (4, 246.50, Some(228.58), 56.58, Some(33.70), 0.230, Some(0.147)),
    (5, 517.15, Some(397.15), 96.75, Some(50.75), 0.187, Some(0.128)),
];

/// Table 4: seconds per function evaluation (blades, N-pass full, N-pass sparse, single
/// full, single sparse). The single-blade N-pass "full" entry, 0.128, is ten times its
/// sparse neighbour and larger than the three-blade one: most likely a misprint of 0.0128.
pub const TABLE4: &[(usize, f64, f64, f64, f64)] = &[
    (1, 0.128, 0.0124, 0.0156, 0.0144),
    (3, 0.0496, 0.0476, 0.1136, 0.0668),
    (4, 0.0728, 0.0672, 0.2152, 0.1008),
    (5, 0.1240, 0.0940, 0.3780, 0.1480),
];
