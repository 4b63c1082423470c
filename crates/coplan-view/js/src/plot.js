// The minimum-clearance plot under the scene: distance (mm) over real time,
// with axes, the current time as a cursor and the closest pair named there.

const MARGIN = { left: 40, right: 12, top: 8, bottom: 20 };

function frameIndexAt(motion, t) {
  const times = motion.times;
  let lo = 0;
  let hi = times.length - 1;
  if (t >= times[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t) lo = mid; else hi = mid;
  }
  return t - times[lo] <= times[hi] - t ? lo : hi;
}

// The clearance of the frame nearest to t: { distanceMm, a, b }, or null.
export function clearanceAt(motion, t) {
  const c = motion.clearance;
  if (!c || !c.distanceMm.length) return null;
  const i = Math.min(frameIndexAt(motion, t), c.distanceMm.length - 1);
  const [a, b] = c.pairs[c.pair[i]];
  return { distanceMm: c.distanceMm[i], a, b };
}

function niceStep(range, ticks) {
  const raw = range / Math.max(ticks, 1);
  const p = 10 ** Math.floor(Math.log10(raw));
  const m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

function scales(canvas, motion) {
  const w = canvas.clientWidth;
  const h = canvas.clientHeight;
  const d = motion.clearance.distanceMm;
  const top = Math.max(...d, 1);
  const bottom = Math.min(0, ...d);
  const duration = Math.max(motion.duration, 1e-9);
  const x = (t) => MARGIN.left + (t / duration) * (w - MARGIN.left - MARGIN.right);
  const y = (v) => MARGIN.top + (1 - (v - bottom) / (top - bottom)) * (h - MARGIN.top - MARGIN.bottom);
  return { w, h, top, bottom, duration, x, y };
}

// The time at a horizontal position of the plot (clamped to the motion).
export function timeAtPlotX(canvas, motion, px) {
  const s = scales(canvas, motion);
  const t = ((px - MARGIN.left) / (s.w - MARGIN.left - MARGIN.right)) * s.duration;
  return Math.min(Math.max(t, 0), s.duration);
}

export function drawClearance(canvas, motion, t) {
  const s = scales(canvas, motion);
  const ratio = window.devicePixelRatio || 1;
  canvas.width = Math.round(s.w * ratio);
  canvas.height = Math.round(s.h * ratio);
  const g = canvas.getContext('2d');
  g.setTransform(ratio, 0, 0, ratio, 0, 0);
  g.clearRect(0, 0, s.w, s.h);
  g.font = '11px system-ui, sans-serif';
  g.strokeStyle = '#999';
  g.fillStyle = '#444';
  g.lineWidth = 1;
  // Axes with ticks: distance (mm) and real time (s).
  g.beginPath();
  g.moveTo(s.x(0), s.y(s.top));
  g.lineTo(s.x(0), s.y(s.bottom));
  g.lineTo(s.x(s.duration), s.y(s.bottom));
  g.stroke();
  g.textAlign = 'right';
  g.textBaseline = 'middle';
  const dy = niceStep(s.top - s.bottom, 3);
  for (let v = Math.ceil(s.bottom / dy) * dy; v <= s.top + 1e-9; v += dy) {
    g.fillText(`${+v.toFixed(3)}`, s.x(0) - 4, s.y(v));
  }
  g.textAlign = 'left';
  g.textBaseline = 'top';
  g.fillText('min. clearance (mm)', s.x(0) + 6, MARGIN.top);
  g.textAlign = 'center';
  g.textBaseline = 'top';
  const dt = niceStep(s.duration, 8);
  for (let v = 0; v <= s.duration + 1e-9; v += dt) {
    // (no tick label under the axis name)
    if (s.x(v) < s.w - 44) g.fillText(`${+v.toFixed(3)}`, s.x(v), s.y(s.bottom) + 3);
  }
  g.textAlign = 'right';
  g.fillText('t (s)', s.w - 2, s.y(s.bottom) + 3);
  // The curve.
  const d = motion.clearance.distanceMm;
  g.strokeStyle = '#1f6fd1';
  g.lineWidth = 1.5;
  g.beginPath();
  d.forEach((v, i) => {
    const px = s.x(motion.times[i]);
    if (i === 0) g.moveTo(px, s.y(v)); else g.lineTo(px, s.y(v));
  });
  g.stroke();
  // The cursor and the pair there.
  const c = clearanceAt(motion, t);
  g.strokeStyle = '#d33';
  g.beginPath();
  g.moveTo(s.x(t), s.y(s.top));
  g.lineTo(s.x(t), s.y(s.bottom));
  g.stroke();
  if (c) {
    const label = `${c.distanceMm.toFixed(1)} mm ${c.a} – ${c.b}`;
    g.fillStyle = '#d33';
    g.textBaseline = 'top';
    g.textAlign = s.x(t) > s.w / 2 ? 'right' : 'left';
    g.fillText(label, s.x(t) + (g.textAlign === 'right' ? -4 : 4), MARGIN.top + 14);
  }
}
