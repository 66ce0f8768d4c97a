// view3d.js - the robot from the engine's forward kinematics (bk_fk link origins, sole poses
// and hand points per frame), drawn as capsules in the robot frame (hip midpoint, x forward,
// y left, z up, metres), with ghost poses at the phase boundaries, the sole and hand paths,
// the ball, the target direction and the planner's region.
import * as THREE from 'three';

// bk_link indices (bk_robot_model.h)
const L = { TORSO: 0, NECK: 1, L_SHOULDER: 3, L_ELBOW: 5, L_HAND: 7, L_PELVIS: 8, L_TIBIA: 11,
  L_ANKLE: 12, R_PELVIS: 14, R_TIBIA: 17, R_ANKLE: 18, R_SHOULDER: 20, R_ELBOW: 22, R_HAND: 24 };

// Capsules: [from, to, radius m]; a point is a link index, 'hipmid', 'sole0/1' or 'hand0/1'.
const SEGMENTS = [
  ['hipmid', L.NECK, 0.045], [L.L_PELVIS, L.R_PELVIS, 0.03], [L.L_SHOULDER, L.R_SHOULDER, 0.035],
  [L.L_PELVIS, L.L_TIBIA, 0.028], [L.L_TIBIA, L.L_ANKLE, 0.025], [L.L_ANKLE, 'sole0', 0.02],
  [L.R_PELVIS, L.R_TIBIA, 0.028], [L.R_TIBIA, L.R_ANKLE, 0.025], [L.R_ANKLE, 'sole1', 0.02],
  [L.L_SHOULDER, L.L_ELBOW, 0.022], [L.L_ELBOW, L.L_HAND, 0.02], [L.L_HAND, 'hand0', 0.018],
  [L.R_SHOULDER, L.R_ELBOW, 0.022], [L.R_ELBOW, L.R_HAND, 0.02], [L.R_HAND, 'hand1', 0.018],
];

const v3 = (a) => new THREE.Vector3(a[0], a[1], a[2]);
function point(frame, p) {
  if (p === 'hipmid') return new THREE.Vector3(0, 0, 0);
  if (p === 'sole0') return v3(frame.sole[0].pos);
  if (p === 'sole1') return v3(frame.sole[1].pos);
  if (p === 'hand0') return v3(frame.hand[0]);
  if (p === 'hand1') return v3(frame.hand[1]);
  return v3(frame.links[p]);
}
const UP = new THREE.Vector3(0, 1, 0);

// Region map colours by bk_plan_refusal code (0 = accepted), shared with the page's legend.
export const REFUSAL_COLORS = ['#2ca02c', '#8c8c8c', '#d62728', '#1f77b4', '#ff7f0e', '#9467bd', '#8c564b'];

export class View3D {
  constructor(canvas) {
    this.canvas = canvas;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf4f6f8);
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 20);
    this.camera.up.set(0, 0, 1);
    this.orbit = { yaw: -0.75, pitch: 0.42, dist: 1.3, target: new THREE.Vector3(0.06, -0.02, -0.03) };
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    sun.position.set(1, -1, 2);
    this.scene.add(sun);
    this.groundZ = -0.2245;
    this.dynamic = new THREE.Group(); // paths, ghosts, region: rebuilt per evaluation
    this.scene.add(this.dynamic);
    this.robot = new THREE.Group();
    this.scene.add(this.robot);
    this.handleGroup = new THREE.Group(); // the selected phase's control points
    this.scene.add(this.handleGroup);
    this.handleMeshes = [];
    this.capsules = SEGMENTS.map(([, , r], k) => {
      const m = new THREE.Mesh(new THREE.CapsuleGeometry(r, 1, 4, 12),
        new THREE.MeshStandardMaterial({ color: k < 3 ? 0x5a6b7d : 0x2f7fd0, roughness: 0.6 }));
      m.userData.radius = r;
      this.robot.add(m);
      return m;
    });
    this.head = new THREE.Mesh(new THREE.SphereGeometry(0.055, 24, 16),
      new THREE.MeshStandardMaterial({ color: 0x5a6b7d, roughness: 0.5 }));
    this.robot.add(this.head);
    this.feet = [0, 1].map(() => {
      const m = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 0.012),
        new THREE.MeshStandardMaterial({ color: 0x2a5f96, roughness: 0.7 }));
      this.robot.add(m);
      return m;
    });
    this.ball = new THREE.Mesh(new THREE.SphereGeometry(0.0325, 24, 16),
      new THREE.MeshStandardMaterial({ color: 0xff7f0e, roughness: 0.4, transparent: true, opacity: 0.7 }));
    this.ball.visible = false;
    this.scene.add(this.ball);
    this.arrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.25, 0xd62728, 0.05, 0.03);
    this.arrow.visible = false;
    this.scene.add(this.arrow);
    this.grid = new THREE.GridHelper(1.2, 24, 0xb0b8c0, 0xd8dde2);
    this.grid.rotation.x = Math.PI / 2;
    this.scene.add(this.grid);
    this.installOrbit();
    this.resize();
    new ResizeObserver(() => { this.resize(); this.render(); }).observe(canvas);
  }

  ray(clientX, clientY) {
    const r = this.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, this.camera);
    return ray;
  }

  installOrbit() {
    let drag = null, hdrag = null;
    this.canvas.addEventListener('pointerdown', (e) => {
      if (e.button !== 0 || this.onGroundClick && e.shiftKey) return;
      this.canvas.setPointerCapture(e.pointerId);
      // a control point under the pointer: drag it in the plane facing the camera
      // P2 = P3 (a curve coming to rest) puts two handles in one place: P3 first
      const hits = this.ray(e.clientX, e.clientY).intersectObjects(this.handleMeshes);
      const hit = hits.find((h) => h.object.userData.key.endsWith('p3') &&
        h.object.position.distanceTo(hits[0].object.position) < 1e-3) || hits[0];
      if (hit && this.onHandleDrag) {
        const n = new THREE.Vector3();
        this.camera.getWorldDirection(n);
        const plane = new THREE.Plane().setFromNormalAndCoplanarPoint(n, hit.object.position);
        const p0 = new THREE.Vector3();
        this.ray(e.clientX, e.clientY).ray.intersectPlane(plane, p0);
        // keep the grab offset: a click without a move leaves the point where it is
        hdrag = { key: hit.object.userData.key, plane, offset: hit.object.position.clone().sub(p0) };
        return;
      }
      drag = { x: e.clientX, y: e.clientY, yaw: this.orbit.yaw, pitch: this.orbit.pitch };
    });
    const handleAt = (e) => {
      const p = new THREE.Vector3();
      if (!this.ray(e.clientX, e.clientY).ray.intersectPlane(hdrag.plane, p)) return null;
      p.add(hdrag.offset);
      return [p.x, p.y, p.z];
    };
    this.canvas.addEventListener('pointermove', (e) => {
      if (hdrag) { const p = handleAt(e); if (p) this.onHandleDrag(hdrag.key, p, false); return; }
      if (!drag) return;
      this.orbit.yaw = drag.yaw - (e.clientX - drag.x) * 0.01;
      this.orbit.pitch = Math.max(-0.2, Math.min(1.5, drag.pitch + (e.clientY - drag.y) * 0.01));
      this.render();
    });
    this.canvas.addEventListener('pointerup', (e) => {
      if (hdrag) { const p = handleAt(e); const k = hdrag.key; hdrag = null; this.onHandleDrag(k, p, true); }
      drag = null;
    });
    this.canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      this.orbit.dist = Math.max(0.3, Math.min(4, this.orbit.dist * Math.exp(e.deltaY * 0.001)));
      this.render();
    }, { passive: false });
    // Shift-click on the ground: place the ball there.
    this.canvas.addEventListener('click', (e) => {
      if (!e.shiftKey || !this.onGroundClick) return;
      const p = this.groundPoint(e.clientX, e.clientY);
      if (p) this.onGroundClick(p);
    });
  }

  groundPoint(clientX, clientY) {
    const ray = this.ray(clientX, clientY);
    const plane = new THREE.Plane(new THREE.Vector3(0, 0, 1), -this.groundZ);
    const hit = new THREE.Vector3();
    return ray.ray.intersectPlane(plane, hit) ? hit : null;
  }

  resize() {
    const w = this.canvas.clientWidth || 640, h = this.canvas.clientHeight || 480;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  placeCapsule(mesh, a, b) {
    const d = new THREE.Vector3().subVectors(b, a);
    const len = Math.max(d.length(), 1e-6);
    mesh.position.copy(a).addScaledVector(d, 0.5);
    mesh.quaternion.setFromUnitVectors(UP, d.divideScalar(len));
    // links are rigid: the geometry is made once per length (and again if a model changes it)
    if (Math.abs((mesh.userData.len || 0) - len) > 1e-4) {
      mesh.geometry.dispose();
      mesh.geometry = new THREE.CapsuleGeometry(mesh.userData.radius, len, 4, 12);
      mesh.userData.len = len;
    }
  }

  placeFoot(mesh, sole, robot) {
    // sole outline around the sole point (bk_robot_model: front, back, inner, outer)
    const [front, back] = robot.sole;
    const side = (robot.sole[2] + robot.sole[3]) / 2;
    const R = sole.rot; // rows
    const m = new THREE.Matrix4().set(R[0][0], R[0][1], R[0][2], 0, R[1][0], R[1][1], R[1][2], 0,
      R[2][0], R[2][1], R[2][2], 0, 0, 0, 0, 1);
    mesh.quaternion.setFromRotationMatrix(m);
    const c = new THREE.Vector3((front - back) / 2, 0, 0.006).applyQuaternion(mesh.quaternion);
    mesh.position.copy(v3(sole.pos)).add(c);
    mesh.scale.set(front + back, 2 * side, 1);
  }

  showFrame(frame, robot) {
    SEGMENTS.forEach(([a, b], k) => this.placeCapsule(this.capsules[k], point(frame, a), point(frame, b)));
    // a limb the IK clamped in this frame (out of reach, at a limit, bad input) turns red;
    // segments 3-5 left leg, 6-8 right leg, 9-11 left arm, 12-14 right arm (bk_ik_report order)
    this.capsules.forEach((m, k) => {
      const limb = k < 3 ? -1 : Math.floor((k - 3) / 3);
      const bad = limb >= 0 && (frame.ik[limb] & 7);
      m.material.color.setHex(bad ? 0xd62728 : k < 3 ? 0x5a6b7d : 0x2f7fd0);
    });
    this.head.position.copy(v3(frame.links[L.NECK])).add(new THREE.Vector3(0, 0, 0.065));
    this.feet.forEach((m, f) => this.placeFoot(m, frame.sole[f], robot));
    this.render();
  }

  // result: bkd_evaluate's; ball [x,y,z] or null; direction rad; regionCells from the grid
  setScene(result, { ball, direction, regionCells, ghosts = true, paths = true }) {
    this.dynamic.clear();
    const frames = result.frames;
    const stand = frames[0].sole;
    this.groundZ = Math.min(stand[0].pos[2], stand[1].pos[2]);
    this.grid.position.set(0.1, 0, this.groundZ - 0.0005);
    const line = (pts, color, opacity = 1) => {
      const g = new THREE.BufferGeometry().setFromPoints(pts);
      const l = new THREE.Line(g, new THREE.LineBasicMaterial({ color, transparent: opacity < 1, opacity }));
      this.dynamic.add(l);
    };
    if (paths) {
      line(frames.map((f) => v3(f.sole[0].pos)), 0x2ca02c);
      line(frames.map((f) => v3(f.sole[1].pos)), 0xd62728);
      line(frames.map((f) => v3(f.hand[0])), 0x9467bd);
      line(frames.map((f) => v3(f.hand[1])), 0x8c564b);
    }
    if (ghosts) {
      // the pose at every phase boundary (the first frame at or after each phase's start)
      const mat = new THREE.LineBasicMaterial({ color: 0x56626e, transparent: true, opacity: 0.7 });
      for (const ph of result.phases.slice(1).concat([{ start: result.motion.duration }])) {
        const f = frames.reduce((best, x) => (Math.abs(x.t - ph.start) < Math.abs(best.t - ph.start) ? x : best));
        const pts = [];
        for (const [a, b] of SEGMENTS) pts.push(point(f, a), point(f, b));
        const g = new THREE.BufferGeometry().setFromPoints(pts);
        this.dynamic.add(new THREE.LineSegments(g, mat));
      }
    }
    if (regionCells) {
      const pos = [], col = [];
      for (const c of regionCells) {
        pos.push(c.x, c.y, this.groundZ + 0.001);
        const p = new THREE.Color(REFUSAL_COLORS[c.code] || '#000000');
        col.push(p.r, p.g, p.b);
      }
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
      g.setAttribute('color', new THREE.Float32BufferAttribute(col, 3));
      this.dynamic.add(new THREE.Points(g, new THREE.PointsMaterial({ size: 0.0045, vertexColors: true })));
    }
    // the planner's dynamic points: where the bent position curves end (orange)
    if (result.plan && result.plan.points) {
      const geo = new THREE.OctahedronGeometry(0.007);
      const mat = new THREE.MeshBasicMaterial({ color: 0xff7f0e });
      for (const p of result.plan.points) {
        if (!p.limb.endsWith('_pos')) continue;
        const m = new THREE.Mesh(geo, mat);
        m.position.copy(v3(p.target));
        this.dynamic.add(m);
      }
    }
    const reg = result.region;
    if (reg && reg.kick_position) {
      // the accepted box in the kick frame: back/forward along the direction, side either way
      const th = direction || 0, u = [Math.cos(th), Math.sin(th)], v = [-u[1], u[0]];
      const k = reg.kick_position, z = this.groundZ + 0.002;
      const corner = (a, s) => new THREE.Vector3(k[0] + a * u[0] + s * v[0], k[1] + a * u[1] + s * v[1], z);
      line([corner(-reg.back, -reg.side), corner(reg.forward, -reg.side), corner(reg.forward, reg.side),
        corner(-reg.back, reg.side), corner(-reg.back, -reg.side)], 0x1f77b4);
    }
    this.ball.visible = !!ball;
    this.arrow.visible = !!ball;
    if (ball) {
      this.ball.position.set(ball[0], ball[1], ball[2]);
      this.arrow.position.set(ball[0], ball[1], this.groundZ + 0.003);
      this.arrow.setDirection(new THREE.Vector3(Math.cos(direction), Math.sin(direction), 0));
    }
  }

  // The control polygons of the selected phase's position curves: curves = [{limb, points:
  // [P0..P3], editable}]; P2 and P3 of editable curves are draggable spheres (key limb|p2 ...).
  setHandles(curves) {
    this.handleGroup.clear();
    this.handleMeshes = [];
    const geo = new THREE.SphereGeometry(0.009, 14, 10), small = new THREE.SphereGeometry(0.005, 10, 8);
    for (const c of curves) {
      const pts = c.points.map(v3);
      const g = new THREE.BufferGeometry().setFromPoints(pts);
      this.handleGroup.add(new THREE.Line(g, new THREE.LineDashedMaterial({ color: 0x333333, dashSize: 0.01, gapSize: 0.006 })).computeLineDistances());
      pts.forEach((p, q) => {
        const editable = c.editable && q >= 2;
        const m = new THREE.Mesh(editable ? geo : small, new THREE.MeshBasicMaterial({ color: editable ? 0xffc107 : 0x888888 }));
        m.position.copy(p);
        m.userData.key = `${c.limb}|p${q}`;
        this.handleGroup.add(m);
        if (editable) this.handleMeshes.push(m);
      });
    }
  }

  // screen position (page pixels) of a handle, for the browser test
  handleScreen(key) {
    const m = this.handleMeshes.find((h) => h.userData.key === key);
    if (!m) return null;
    const p = m.position.clone().project(this.camera), r = this.canvas.getBoundingClientRect();
    return { x: r.left + ((p.x + 1) / 2) * r.width, y: r.top + ((1 - p.y) / 2) * r.height };
  }

  render() {
    const o = this.orbit;
    this.camera.position.set(o.target.x + o.dist * Math.cos(o.pitch) * Math.cos(o.yaw),
      o.target.y + o.dist * Math.cos(o.pitch) * Math.sin(o.yaw), o.target.z + o.dist * Math.sin(o.pitch));
    this.camera.lookAt(o.target);
    this.renderer.render(this.scene, this.camera);
  }
}
