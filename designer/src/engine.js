// engine.js - the firmware in the page: a thin wrapper over build/designer/site/bezkick.wasm
// (designer/wasm/bkd_api.c). Every number the designer shows comes through here.

export async function loadEngine() {
  if (typeof globalThis.createBezkick !== 'function')
    throw new Error('bezkick.js (the WebAssembly engine) did not load');
  const M = await globalThis.createBezkick();
  const ctx = M._bkd_create();
  if (!ctx) throw new Error('engine: out of memory');
  const evaluate = M.cwrap('bkd_evaluate', 'string',
    ['number', 'string', 'number', 'number', 'number', 'number', 'number', 'number', 'number', 'string']);
  const validate = M.cwrap('bkd_validate', 'string', ['number', 'string']);
  const grid = M.cwrap('bkd_region_grid', 'string',
    ['number', 'number', 'number', 'number', 'number', 'number', 'number', 'number', 'number', 'string']);
  const mirrorDiff = M.cwrap('bkd_mirror_difference', 'number', ['number', 'string', 'string']);
  const version = M.cwrap('bkd_version', 'string', []);
  return {
    version: version(),
    // text: motion file; opts: {mirror, ball: [x,y,z] | null, direction (rad), dt, robot}
    evaluate(text, opts) {
      const b = opts.ball;
      return JSON.parse(evaluate(ctx, text, opts.mirror ? 1 : 0, b ? 1 : 0,
        b ? b[0] : 0, b ? b[1] : 0, b ? b[2] : 0, opts.direction || 0, opts.dt || 0.02,
        opts.robot || 'nao_v5'));
    },
    // {ok: summary} or {error: loader message}
    validate(text) { return JSON.parse(validate(ctx, text)); },
    // planner verdict per ball of a grid, for the motion of the last evaluate()
    regionGrid(x0, x1, nx, y0, y1, ny, z, direction, robot) {
      return JSON.parse(grid(ctx, x0, x1, nx, y0, y1, ny, z, direction, robot || 'nao_v5'));
    },
    // max difference between the engine's bk_motion_mirror(a) and b (-1: a text is invalid)
    mirrorDifference(a, b) { return mirrorDiff(ctx, a, b); },
  };
}
