// URL query parameters that mirror `limner-play render` (runtime/tool/scene_options.cpp):
// the same names, syntax, defaults and order of application, so a link and a command line
// show the same view. Errors are thrown as messages naming the parameter.
import type { NamedView } from './pack';
import type { Scene } from './scene';
import { extent } from './scene';
import { axisPlane, objectDefaults, orbitCamera, type ObjectParams, type Renderer, type Vec3, type ViewState } from './render/renderer';

export interface PageParams {
  pack: string | null;
  size: [number, number] | null;  // null: fill the window
  ui: boolean;
  query: URLSearchParams;
}

function floats(text: string, min: number, max: number, what: string): number[] {
  const parts = text.split(',');
  const out = parts.map((p) => (p.trim() === '' ? NaN : Number(p)));
  if (out.length < min || out.length > max || out.some((x) => !Number.isFinite(x))) throw new Error(`${what}`);
  return out;
}

export function readPageParams(search: string): PageParams {
  const q = new URLSearchParams(search);
  let size: [number, number] | null = null;
  const s = q.get('size');
  if (s !== null) {
    const m = /^(\d+)x(\d+)$/.exec(s);
    if (!m || +m[1] < 1 || +m[2] < 1 || +m[1] > 16384 || +m[2] > 16384) throw new Error(`size=${s}: needs WxH pixels, 1..16384`);
    size = [+m[1], +m[2]];
  }
  return { pack: q.get('pack'), size, ui: q.get('ui') !== '0', query: q };
}

// A view of the pack's VIEW section applied as view_state.cpp apply_view does.
export function applyNamedView(r: Renderer, view: NamedView, warn: (msg: string) => void): void {
  const s = r.scene, v = r.view;
  v.mode = view.mode;
  v.sampleDistance = view.sampleDistance ?? 0.5;
  if (view.camera) v.camera = { eye: [...view.camera.eye] as Vec3, target: [...view.camera.target] as Vec3, up: [...view.camera.up] as Vec3, fov: view.camera.fov };
  else { const o = view.orbit ?? { yaw: 60, pitch: 25, distance: 1 }; v.camera = orbitCamera(s, o.yaw, o.pitch, o.distance, v.camera.fov); }
  v.plane = view.plane ? { point: [...view.plane.point] as Vec3, normal: normalised(view.plane.normal) } : axisPlane(s, 2, 0.5);
  const sv = view.slice ?? { pan: [0, 0], zoom: 1, rotation: 0 };
  [v.panX, v.panY, v.zoom, v.rotation] = [sv.pan[0], sv.pan[1], sv.zoom, sv.rotation];
  v.clips = view.clipPlanes.slice(0, 4).map((c) => ({ point: [...c.point] as Vec3, normal: normalised(c.normal) }));
  v.ellipsoid = view.ellipsoid ? { center: [...view.ellipsoid.center] as Vec3, radii: [...view.ellipsoid.radii] as Vec3, falloff: view.ellipsoid.falloff } : null;
  r.params = objectDefaults(s);
  for (const o of view.objects) {
    const i = s.objects.findIndex((x) => x.name === o.name);
    if (i < 0) { warn(`view '${view.name}' names object '${o.name}', which the pack no longer has; ignoring it`); continue; }
    const p: ObjectParams = r.params[i];
    if (o.visible !== undefined) p.visible = o.visible;
    if (o.cutaway !== undefined) p.cutaway = o.cutaway;
    if (o.opacity !== undefined) p.opacity = o.opacity;
    if (o.renderScale !== undefined) p.renderScale = o.renderScale;
    if (o.ambient !== undefined) p.ambient = o.ambient;
    if (o.diffuse !== undefined) p.diffuse = o.diffuse;
    if (o.silhouetteRgb) p.silhouetteRgb = [...o.silhouetteRgb] as Vec3;
    if (o.silhouetteStrength !== undefined) p.silhouetteStrength = o.silhouetteStrength;
  }
  const light = view.light ?? { direction: [-0.4, 0.6, 1], viewRelative: true };
  v.light = [...light.direction] as Vec3;
  v.lightViewRelative = light.viewRelative;
  v.background = (view.background ? view.background.map((c) => Math.min(Math.max(c, 0), 1)) : [0, 0, 0, 1]) as ViewState['background'];
  r.markObjectsDirty();
}

function normalised(n: readonly number[]): Vec3 {
  const l = Math.hypot(n[0], n[1], n[2]);
  return [n[0] / l, n[1] / l, n[2] / l];
}

// The orbit angles that look at the volume centre as `eye` does (view_state.cpp orbit_of_camera).
export function orbitOf(s: Scene, eye: Vec3, fov: number): { yaw: number; pitch: number; distance: number } {
  const e = extent(s);
  const d = [eye[0] - e[0] / 2, eye[1] - e[1] / 2, eye[2] - e[2] / 2];
  const len = Math.hypot(d[0], d[1], d[2]);
  const radius = 0.5 * Math.hypot(e[0], e[1], e[2]);
  const frame = (radius / Math.sin(((fov > 0 ? fov : 30) * Math.PI) / 360)) * 1.02;
  if (len < 1e-6) return { yaw: 60, pitch: 25, distance: 1 };
  return { yaw: (Math.atan2(d[1], d[0]) * 180) / Math.PI, pitch: (Math.asin(d[2] / len) * 180) / Math.PI, distance: len / frame };
}

// Applies the render options of the query to `r` in scene_options.cpp's order. `view=NAME`
// starts from that view; then only the options given change it.
export function applyQuery(r: Renderer, q: URLSearchParams, warn: (msg: string) => void): void {
  const s = r.scene, v = r.view, ext = extent(s);
  const viewName = q.get('view');
  if (viewName !== null) {
    const view = s.views.find((x) => x.name === viewName);
    if (!view) {
      const names = s.views.map((x) => `'${x.name}'`).join(', ');
      throw new Error(`no view named '${viewName}' (the pack has ${names || 'no views'})${s.viewsError ? `; ${s.viewsError}` : ''}`);
    }
    applyNamedView(r, view, warn);
  }
  const over = viewName !== null;
  const mode = q.get('mode');
  if (mode !== null && mode !== 'slice' && mode !== 'volume') throw new Error(`mode=${mode}: must be slice or volume`);
  if (mode !== null || !over) v.mode = mode === 'slice' ? 'slice' : 'volume';
  const sd = q.get('sample-distance');
  if (sd !== null) {
    const x = floats(sd, 1, 1, 'sample-distance needs a number')[0];
    if (x < 0.05 || x > 8) throw new Error('sample-distance: must be 0.05..8 voxels');
    v.sampleDistance = x;
  } else if (!over) v.sampleDistance = 0.5;

  let orbit = over ? orbitOf(s, v.camera.eye, v.camera.fov) : { yaw: 60, pitch: 25, distance: 1 };
  const cam = q.get('camera');
  if (cam !== null) {
    const c = floats(cam, 2, 3, 'camera needs YAW,PITCH[,DISTANCE]');
    orbit = { yaw: c[0], pitch: c[1], distance: c.length > 2 ? c[2] : 1 };
  }
  const fovText = q.get('fov');
  let fov = v.camera.fov;
  if (fovText !== null) {
    fov = floats(fovText, 1, 1, 'fov needs a number')[0];
    if (fov < 1 || fov > 179) throw new Error('fov: must be 1..179 degrees');
    v.camera.fov = fov;
  }
  if (!over || cam !== null) v.camera = orbitCamera(s, orbit.yaw, orbit.pitch, orbit.distance, fov);
  const eye = q.get('eye');
  if (eye !== null) {
    v.camera.eye = floats(eye, 3, 3, 'eye needs X,Y,Z') as Vec3;
    const t = q.get('target'), up = q.get('up');
    if (t !== null) v.camera.target = floats(t, 3, 3, 'target needs X,Y,Z') as Vec3;
    if (up !== null) v.camera.up = floats(up, 3, 3, 'up needs X,Y,Z') as Vec3;
  }
  const sliceView = q.get('slice-view');
  if (sliceView !== null) {
    const c = floats(sliceView, 3, 3, 'slice-view needs PAN_X,PAN_Y,ZOOM with ZOOM > 0');
    if (!(c[2] > 0)) throw new Error('slice-view needs PAN_X,PAN_Y,ZOOM with ZOOM > 0');
    [v.panX, v.panY, v.zoom, v.rotation] = [c[0], c[1], c[2], 0];
  }
  const plane = q.get('plane');
  if (plane !== null) {
    const m = /^([xyz])=(.*)$/.exec(plane);
    if (m) v.plane = axisPlane(s, 'xyz'.indexOf(m[1]), floats(m[2], 1, 1, 'plane AXIS=FRACTION needs a number')[0]);
    else {
      const c = floats(plane, 6, 6, 'plane needs AXIS=FRACTION or PX,PY,PZ,NX,NY,NZ');
      if (Math.hypot(c[3], c[4], c[5]) <= 1e-9) throw new Error('plane: zero normal');
      v.plane = { point: [c[0], c[1], c[2]], normal: normalised(c.slice(3)) };
    }
  }
  const cuts = q.getAll('cut');
  if (over && cuts.length) { v.clips = []; v.ellipsoid = null; }  // cut= replaces the view's cutaways
  for (const cut of cuts) applyCut(v, cut, ext);

  const find = (name: string) => {
    const i = s.objects.findIndex((o) => o.name === name);
    if (i < 0) throw new Error(`no object named '${name}' in the pack`);
    return i;
  };
  for (const name of q.getAll('hide')) r.params[find(name)].visible = false;
  for (const item of q.getAll('opacity')) {
    const eq = item.lastIndexOf('=');
    const x = eq < 0 ? NaN : Number(item.slice(eq + 1));
    if (eq < 0 || item.slice(eq + 1) === '' || !Number.isFinite(x) || x < 0) throw new Error('opacity needs NAME=VALUE');
    r.params[find(item.slice(0, eq))].opacity = x;
  }
  const bg = q.get('background');
  if (bg !== null) {
    const c = floats(bg, 3, 4, 'background needs R,G,B[,A]');
    if (c.length === 3) c.push(1);
    v.background = c.map((x) => Math.min(Math.max(x, 0), 1)) as ViewState['background'];
  }
  const light = q.get('light');
  if (light !== null) {
    const c = floats(light, 3, 3, 'light needs X,Y,Z');
    if (Math.hypot(c[0], c[1], c[2]) <= 1e-9) throw new Error('light: direction must be non-zero');
    v.light = c as Vec3;
    v.lightViewRelative = true;
  }
  r.markObjectsDirty();
}

// cut=x>F / y<F ... / plane:PX,PY,PZ,NX,NY,NZ / ellipsoid:CX,CY,CZ,RX,RY,RZ[,FALLOFF]
export function applyCut(v: ViewState, cut: string, ext: Vec3): void {
  if (cut.startsWith('ellipsoid:')) {
    const c = floats(cut.slice(10), 6, 7, 'cut ellipsoid: needs CX,CY,CZ,RX,RY,RZ[,FALLOFF]');
    const radii = [c[3] * ext[0], c[4] * ext[1], c[5] * ext[2]] as Vec3;
    const falloff = c.length > 6 ? c[6] : 0.2;
    if (radii.some((x) => !(x > 0)) || falloff < 0) throw new Error('cut ellipsoid: needs positive radii and falloff >= 0');
    v.ellipsoid = { center: [c[0] * ext[0], c[1] * ext[1], c[2] * ext[2]], radii, falloff };
    return;
  }
  if (v.clips.length >= 4) throw new Error('at most 4 clip planes');
  const point: Vec3 = [ext[0] / 2, ext[1] / 2, ext[2] / 2], normal: Vec3 = [0, 0, 0];
  const m = /^([xyz])([<>])(.*)$/.exec(cut);
  if (cut.startsWith('plane:')) {
    const c = floats(cut.slice(6), 6, 6, 'cut plane: needs PX,PY,PZ,NX,NY,NZ');
    point.splice(0, 3, c[0], c[1], c[2]);
    normal.splice(0, 3, c[3], c[4], c[5]);
    if (Math.hypot(c[3], c[4], c[5]) <= 1e-9) throw new Error('cut plane: needs a non-zero normal');
  } else if (m) {
    const axis = 'xyz'.indexOf(m[1]);
    point[axis] = floats(m[3], 1, 1, 'cut AXIS>F needs a fraction')[0] * ext[axis];
    normal[axis] = m[2] === '>' ? 1 : -1;
  } else {
    throw new Error(`cut '${cut}' is not x>F, plane:..., or ellipsoid:...`);
  }
  v.clips.push({ point, normal: normalised(normal) });
}

// The inverse of applyQuery: parameters that redraw the renderer's current view, for links.
// What limner-play render has no option for is left out: a slice's rotation, a world-space
// light, and showing an object its record hides.
export function viewQuery(r: Renderer): URLSearchParams {
  const s = r.scene, v = r.view, ext = extent(s);
  const q = new URLSearchParams();
  const list = (xs: readonly number[]) => xs.map((x) => String(x)).join(',');
  q.set('mode', v.mode);
  q.set('eye', list(v.camera.eye));
  q.set('target', list(v.camera.target));
  q.set('up', list(v.camera.up));
  q.set('fov', String(v.camera.fov));
  q.set('plane', list([...v.plane.point, ...v.plane.normal]));
  if (v.panX !== 0 || v.panY !== 0 || v.zoom !== 1) q.set('slice-view', list([v.panX, v.panY, v.zoom]));
  for (const c of v.clips) q.append('cut', `plane:${list([...c.point, ...c.normal])}`);
  if (v.ellipsoid) {
    const e = v.ellipsoid;
    q.append('cut', `ellipsoid:${list([...e.center.map((c, i) => c / ext[i]), ...e.radii.map((c, i) => c / ext[i]), e.falloff])}`);
  }
  const defaults = objectDefaults(s);
  r.params.forEach((p, i) => {
    const name = s.objects[i].name;
    if (!p.visible && defaults[i].visible) q.append('hide', name);
    if (p.opacity !== defaults[i].opacity) q.append('opacity', `${name}=${p.opacity}`);
  });
  if (v.background.some((c, i) => c !== [0, 0, 0, 1][i])) q.set('background', list(v.background));
  if (v.lightViewRelative && v.light.some((c, i) => c !== [-0.4, 0.6, 1][i])) q.set('light', list(v.light));
  if (v.sampleDistance !== 0.5) q.set('sample-distance', String(v.sampleDistance));
  return q;
}
