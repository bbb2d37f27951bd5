// The student's panel (lil-gui): mode, plane position and tilt, per-object visibility and
// opacity, cutaways, the pack's named views, and opening another pack.
import GUI from 'lil-gui';
import { applyNamedView } from './params';
import { axisPlane, orbitCamera, type Renderer, type Vec3 } from './render/renderer';
import { extent } from './scene';

export interface PanelHooks {
  changed(): void;
  openFile(): void;
  shareLink(): void;  // a link that redraws this view
  setQuality(scale: number): void;  // drawing-buffer pixels per CSS pixel (of the device ratio)
}

export function buildPanel(r: Renderer, hooks: PanelHooks, warn: (msg: string) => void): GUI {
  const gui = new GUI({ title: `limner — ${r.scene.name}` });
  const s = r.scene, v = r.view, ext = extent(s);
  const changed = () => hooks.changed();
  const state = {
    mode: v.mode,
    axis: 'z',
    position: 0.5,
    tiltX: 0,
    tiltY: 0,
    quality: 1,
    cutAxis: 'none',
    cutAt: 0.5,
    keepFar: false,
    view: '',
    background: '#000000',
    open: () => hooks.openFile(),
    share: () => hooks.shareLink(),
    reset: () => {
      v.camera = orbitCamera(s, 60, 25, 1);
      Object.assign(v, { panX: 0, panY: 0, zoom: 1, rotation: 0 });
      changed();
    },
  };
  // The plane: an axis, a position along it, and a tilt about the other two axes.
  const updatePlane = () => {
    const axis = 'xyz'.indexOf(state.axis);
    const p = axisPlane(s, axis, state.position);
    const a = (state.tiltX * Math.PI) / 180, b = (state.tiltY * Math.PI) / 180;
    const u = (axis + 1) % 3, w = (axis + 2) % 3;
    const n: Vec3 = [0, 0, 0];
    n[axis] = Math.cos(a) * Math.cos(b);
    n[u] = Math.sin(a);
    n[w] = Math.cos(a) * Math.sin(b);
    v.plane = { point: p.point, normal: n };
    changed();
  };
  const updateCut = () => {
    v.clips = [];
    if (state.cutAxis !== 'none') {
      const axis = 'xyz'.indexOf(state.cutAxis);
      const point: Vec3 = [ext[0] / 2, ext[1] / 2, ext[2] / 2], normal: Vec3 = [0, 0, 0];
      point[axis] = state.cutAt * ext[axis];
      normal[axis] = state.keepFar ? -1 : 1;
      v.clips.push({ point, normal });
    }
    changed();
  };

  gui.add(state, 'mode', ['slice', 'volume']).name('mode').onChange((m: 'slice' | 'volume') => { v.mode = m; changed(); });
  const plane = gui.addFolder('slice plane');
  plane.add(state, 'axis', ['x', 'y', 'z']).onChange(updatePlane);
  plane.add(state, 'position', 0, 1, 0.001).onChange(updatePlane);
  plane.add(state, 'tiltX', -60, 60, 1).name('tilt 1 (°)').onChange(updatePlane);
  plane.add(state, 'tiltY', -60, 60, 1).name('tilt 2 (°)').onChange(updatePlane);

  const objects = gui.addFolder('objects');
  s.objects.forEach((o, i) => {
    const p = r.params[i];
    const row = objects.addFolder(o.name || `object ${i + 1}`);
    row.add(p, 'visible').onChange(() => { r.markObjectsDirty(); changed(); });
    row.add(p, 'opacity', 0, Math.max(1, p.opacity), 0.01).onChange(() => { r.markObjectsDirty(); changed(); });
    row.close();
  });

  const cut = gui.addFolder('cutaway (volume)');
  cut.add(state, 'cutAxis', ['none', 'x', 'y', 'z']).name('clip axis').onChange(updateCut);
  cut.add(state, 'cutAt', 0, 1, 0.001).name('clip at').onChange(updateCut);
  cut.add(state, 'keepFar').name('keep the far side').onChange(updateCut);
  cut.close();

  if (s.views.length) {
    state.view = s.views[0].name;
    gui.add(state, 'view', s.views.map((x) => x.name)).name('saved view').onChange((name: string) => {
      const view = s.views.find((x) => x.name === name);
      if (view) { applyNamedView(r, view, warn); state.mode = v.mode; gui.controllersRecursive().forEach((c) => c.updateDisplay()); changed(); }
    });
  }
  const look = gui.addFolder('display');
  look.add(v, 'sampleDistance', 0.1, 2, 0.05).name('ray step (voxels)').onChange(changed);
  look.add(state, 'quality', { full: 1, half: 0.5, quarter: 0.25 }).name('resolution').onChange((q: number) => hooks.setQuality(q));
  look.addColor(state, 'background').onChange((hex: string) => {
    const n = parseInt(hex.slice(1), 16);
    v.background = [(n >> 16) / 255, ((n >> 8) & 255) / 255, (n & 255) / 255, 1];
    changed();
  });
  look.close();
  gui.add(state, 'reset').name('reset camera');
  gui.add(state, 'share').name('link to this view');
  gui.add(state, 'open').name('open a pack…');
  if (window.innerWidth < 700) gui.close();  // a phone or a narrow window: the view first, the panel a tap away
  return gui;
}
