// Mouse and touch: one pointer drags (orbit in volume mode, pan in slice mode), a second
// pointer pinches (zoom), the wheel zooms, right/middle button or shift-drag pans the volume.
import { vec3 } from 'gl-matrix';
import type { Renderer, Vec3 } from './render/renderer';
import { extent } from './scene';

export function attachInteraction(canvas: HTMLCanvasElement, renderer: () => Renderer | null, changed: (interacting: boolean) => void): void {
  const pointers = new Map<number, { x: number; y: number }>();
  let pinch = 0;
  canvas.style.touchAction = 'none';
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    canvas.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    if (pointers.size === 2) pinch = spread();
  });
  const end = (e: PointerEvent) => {
    pointers.delete(e.pointerId);
    if (pointers.size < 2) pinch = 0;
    if (pointers.size === 0) changed(false);
  };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);
  canvas.addEventListener('pointermove', (e) => {
    const r = renderer();
    const last = pointers.get(e.pointerId);
    if (!r || !last) return;
    const dx = e.clientX - last.x, dy = e.clientY - last.y;
    last.x = e.clientX;
    last.y = e.clientY;
    if (pointers.size >= 2) {
      const now = spread();
      if (pinch > 0 && now > 0) zoom(r, pinch / now);
      pinch = now;
    } else if (r.view.mode === 'slice') {
      panSlice(r, dx, dy, canvas);
    } else if (e.shiftKey || (e.buttons & 6) !== 0) {
      panVolume(r, dx, dy, canvas);
    } else {
      orbit(r, -dx * 0.4, dy * 0.4);
    }
    changed(true);
  });
  canvas.addEventListener('wheel', (e) => {
    const r = renderer();
    if (!r) return;
    e.preventDefault();
    zoom(r, Math.exp(e.deltaY * 0.0015));
    changed(true);
    window.clearTimeout((canvas as unknown as { wheelTimer?: number }).wheelTimer);
    (canvas as unknown as { wheelTimer?: number }).wheelTimer = window.setTimeout(() => changed(false), 150);
  }, { passive: false });

  function spread(): number {
    const [a, b] = [...pointers.values()];
    return a && b ? Math.hypot(a.x - b.x, a.y - b.y) : 0;
  }
}

// Turns the eye about the target: yaw about world +z, pitch towards the poles (kept off them).
export function orbit(r: Renderer, yawDegrees: number, pitchDegrees: number): void {
  const c = r.view.camera;
  const d = vec3.sub(vec3.create(), c.eye, c.target);
  const len = vec3.length(d);
  const yaw = Math.atan2(d[1], d[0]) + (yawDegrees * Math.PI) / 180;
  let pitch = Math.asin(Math.min(Math.max(d[2] / len, -1), 1)) + (pitchDegrees * Math.PI) / 180;
  pitch = Math.min(Math.max(pitch, (-89 * Math.PI) / 180), (89 * Math.PI) / 180);
  c.eye = [c.target[0] + len * Math.cos(pitch) * Math.cos(yaw), c.target[1] + len * Math.cos(pitch) * Math.sin(yaw), c.target[2] + len * Math.sin(pitch)];
  c.up = [0, 0, 1];
}

function zoom(r: Renderer, factor: number): void {
  if (r.view.mode === 'slice') {
    r.view.zoom = Math.min(Math.max(r.view.zoom / factor, 0.05), 100);
    return;
  }
  const c = r.view.camera;
  const d = vec3.sub(vec3.create(), c.eye, c.target);
  vec3.scale(d, d, Math.min(Math.max(factor, 0.5), 2));
  const len = vec3.length(d);
  if (len < 1 || len > 1e5) return;
  c.eye = [c.target[0] + d[0], c.target[1] + d[1], c.target[2] + d[2]];
}

function panVolume(r: Renderer, dx: number, dy: number, canvas: HTMLCanvasElement): void {
  const c = r.view.camera;
  const f = vec3.normalize(vec3.create(), vec3.sub(vec3.create(), c.target, c.eye));
  const right = vec3.normalize(vec3.create(), vec3.cross(vec3.create(), f, c.up));
  const up = vec3.cross(vec3.create(), right, f);
  const dist = vec3.distance(c.eye, c.target);
  const mmPerPixel = (2 * dist * Math.tan((c.fov * Math.PI) / 360)) / canvas.clientHeight;
  const move = vec3.scaleAndAdd(vec3.create(), vec3.scale(vec3.create(), right, -dx * mmPerPixel), up, dy * mmPerPixel);
  const add = (p: Vec3): Vec3 => [p[0] + move[0], p[1] + move[1], p[2] + move[2]];
  c.eye = add(c.eye);
  c.target = add(c.target);
}

function panSlice(r: Renderer, dx: number, dy: number, canvas: HTMLCanvasElement): void {
  const ext = extent(r.scene);
  const aspect = canvas.clientWidth / canvas.clientHeight;
  const base = (0.5 * Math.max(...ext)) / Math.max(r.view.zoom, 1e-3);
  const halfV = aspect >= 1 ? base : base / aspect;
  const mmPerPixel = (2 * halfV) / canvas.clientHeight;
  r.view.panX -= dx * mmPerPixel;
  r.view.panY += dy * mmPerPixel;
}
