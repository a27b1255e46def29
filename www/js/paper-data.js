// The numbers printed in the paper (seed/001: Gaonkar, Simha Prasad & Sastry), transcribed
// from its Tables 2 to 5 to be shown beside ours. They are the paper's, not computed here.
// Times are CPU seconds on an IBM 360/44.

/** Table 2, single blade: exponents (lag pair, flap pair), errors and CPU times. */
export const TABLE2 = [
  { method: 'Bulirsch-Stoer O(h⁸) (reference)', match: ['drebs8', 'bulirsch-stoer'], lag: [-0.003531, 0.389068], flap: [-0.308186, 0.107021], rel: [null, null], digits: [null, null], modulus: [null, null], npass: null, single: null },
  { method: 'Runge-Kutta-Gill O(h⁴)', match: ['rkgill'], lag: [-0.003519, 0.388323], flap: [-0.308026, 0.106284], rel: [0.0034, 0.00052], digits: [3, 3], modulus: [0.00075, 0.00039], npass: 36, single: 17 },
  { method: 'Runge-Kutta-Fehlberg O(h⁴)', match: ['rkf45'], lag: [-0.003519, 0.388323], flap: [-0.308026, 0.106284], rel: [0.0034, 0.00052], digits: [3, 3], modulus: [0.00075, 0.00039], npass: 36, single: 17 },
  { method: 'Hamming O(h⁴)', match: ['hamming'], lag: [-0.003519, 0.388323], flap: [-0.308026, 0.106284], rel: [0.0034, 0.00052], digits: [3, 3], modulus: [0.00075, 0.00039], npass: 17, single: 7 },
  { method: 'Bulirsch-Stoer O(h⁴)', match: ['drebs4'], lag: [-0.003519, 0.389037], flap: [-0.308611, 0.107318], rel: [0.0034, 0.0014], digits: [3, 3], modulus: [0.00003, 0.00050], npass: 442, single: 293 },
  { method: 'Gear', match: ['gear', 'gear4', 'gear5'], lag: [-0.003516, 0.389381], flap: [-0.308968, 0.107751], rel: [0.0042, 0.0025], digits: [3, 3], modulus: [0.00031, 0.00098], npass: 89, single: 54 },
  { method: 'Gordon-Shampine', match: ['shampine-gordon'], lag: [-0.003519, 0.388323], flap: [-0.308026, 0.107284], rel: [0.0034, 0.00052], digits: [3, 3], modulus: [0.00075, 0.00039], npass: 27, single: 16 },
];

const BLADES = [1, 3, 4, 5];
const row = (blades, npFull, npSparse, spFull, spSparse, rFull, rSparse) => ({ blades, npFull, npSparse, spFull, spSparse, rFull, rSparse });

/** Table 3: CPU seconds of the FTM by Hamming's method, from the computer ('*': no appreciable sparseness). */
export const TABLE3 = [
  row(1, 17, null, 7, null, 0.412, null),
  row(3, 168, 152, 54, 40, 0.322, 0.263),
  row(4, 317, 281, 98, 66, 0.310, 0.235),
  row(5, 551, 482, 160, 99, 0.291, 0.205),
];

/** Table 4: seconds for one function evaluation, from the computer. */
export const TABLE4 = [
  { blades: 1, npFull: 0.128, npSparse: 0.0124, spFull: 0.0156, spSparse: 0.0144 },
  { blades: 3, npFull: 0.0496, npSparse: 0.0476, spFull: 0.1136, spSparse: 0.0668 },
  { blades: 4, npFull: 0.0728, npSparse: 0.0672, spFull: 0.2152, spSparse: 0.1008 },
  { blades: 5, npFull: 0.1240, npSparse: 0.0940, spFull: 0.3780, spSparse: 0.1480 },
];

/** Table 5: CPU seconds from the analysis, eqs. (12) and (13). */
export const TABLE5 = [
  row(1, 10.32, null, 3.20, null, 0.310, null),
  row(3, 126.65, 121.86, 30.33, 20.98, 0.240, 0.172),
  row(4, 246.50, 228.58, 56.58, 33.70, 0.230, 0.147),
  row(5, 517.15, 397.15, 96.75, 50.75, 0.187, 0.128),
];

export { BLADES };
