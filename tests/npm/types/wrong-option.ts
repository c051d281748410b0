// Three type errors that tsc --noEmit must report (tests/npm/package.test.mjs): a string for a
// numeric option, a misspelt option, and a method that does not exist.
import { psd, kalman } from 'gpsnoise';

declare const x: Float64Array;
psd(x, 1, { nperseg: '4096' });
psd(x, 1, { windw: 'hann' });
kalman('rts', { dt_s: 1, q: 0, d: 1, v: 1, psi: 0.5 }, x, x);
