// Page helpers: errors as data and their valid ranges in words, and the
// grid period nearest a chosen one. No solver work here (that is work.js).

/**
 * An error as data: the solver's Errors carry the field name in `parameter`
 * and, for a field of its table, the valid range in words in `range`.
 */
export function errorOf(e) {
  return { message: (e && e.message) || String(e), parameter: (e && e.parameter) || null, range: (e && e.range) || null };
}

/**
 * What the page shows of an error's `range` (the solver's table's valid
 * range in words): `{note, title}`; `note` (" Valid range of x: …") only when
 * the message does not state a valid range or values itself, `title` (the
 * tooltip) always when the error has a range.
 */
export function rangeText(err) {
  if (!err || !err.range) return { note: '', title: err ? err.message : '' };
  const line = `Valid ${/^[a-z]/i.test(err.range) && !/^whole/.test(err.range) ? 'values' : 'range'} of ${err.parameter}: ${err.range}`;
  const stated = /valid (range|values?)/i.test(err.message || '');
  return { note: stated ? '' : ` ${line}.`, title: `${err.message}\n${line}` };
}

/** Index of the value of `values` nearest `t` (the first of equals), -1 if none. */
export function nearestIndex(values, t) {
  let best = -1;
  values.forEach((v, i) => { if (best < 0 || Math.abs(v - t) < Math.abs(values[best] - t)) best = i; });
  return best;
}

/** The point of `points` whose `period` is nearest `t` (a grid period), or null. */
export function nearestPoint(points, t) {
  const i = nearestIndex(points.map((p) => p.period), t);
  return i < 0 ? null : points[i];
}
