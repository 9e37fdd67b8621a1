"""Writes the scenario library sim/scenarios/*.yaml (all but the paper's two scenes, which
are written by hand).  Run: python tools/make_library.py.  The cluttered field is drawn
with numpy default_rng(7), so the files are reproducible."""

import pathlib
import textwrap

import numpy as np

OUT = pathlib.Path(__file__).resolve().parent.parent / 'sim' / 'scenarios'
def scene(name, desc, obstacles, *, goal=(1500, 0), start=(0, 0, 100, 90), bounds=None,
          seabed='{flat: 250}', path=None, extra='', expect='{outcome: goal, min_clearance: 5}', dur=None, gz=100, comment=''):
    sx, sy, sz, sh = start
    gx, gy = goal
    if bounds is None:
        xs = [sx, gx]; ys = [sy, gy]
        bounds = [min(xs) - 300, max(xs) + 300, min(ys) - 500, max(ys) + 500]
    lines = []
    if comment:
        lines += ['# ' + l for l in textwrap.wrap(comment, 86)]
    lines += [f'name: {name}', f'description: "{desc}"', f'bounds: {bounds}', f'seabed: {seabed}']
    if obstacles:
        lines.append('obstacles:')
        lines += [f'  - {o}' for o in obstacles]
    lines.append(f'start: {{x: {sx}, y: {sy}, depth: {sz}, heading: {sh}}}')
    lines.append(f'goal: {{x: {gx}, y: {gy}, depth: {gz}}}')
    if path:
        lines.append(f'path: {path}')
    if extra:
        lines.append(extra)
    d = dur or int(round((abs(gx - sx) + abs(gy - sy)) / 2.0 * 2.2 + 400, -2))
    lines.append(f'duration: {d}')
    lines.append('expect:')
    lines.append(f'  supervised: {expect}')
    (OUT / f'{name}.yaml').write_text('\n'.join(lines) + '\n')

scene('open_water', 'no obstacle: go-to-destination alone', [], goal=(1500, 300),
      expect='{outcome: goal, visits: [S1], max_time: 900}')
scene('cube_ahead', 'one tall cube straight ahead on the path', ['{box: [700, 850, -75, 75], top: 20}'])
scene('cube_offset_left', 'a tall cube ahead, offset to the left (north) of the path', ['{box: [700, 850, -20, 130], top: 20}'])
scene('cube_offset_right', 'a tall cube ahead, offset to the right (south) of the path', ['{box: [700, 850, -130, 20], top: 20}'])
scene('two_cubes_wide_gap', 'two tall cubes with a 160 m gap on the path', ['{box: [700, 850, 80, 230], top: 20}', '{box: [700, 850, -230, -80], top: 20}'])
scene('two_cubes_narrow_gap', 'two tall cubes with a 40 m gap on the path: the side beams pass outside it, the vehicle threads it', ['{box: [700, 850, 20, 170], top: 20}', '{box: [700, 850, -170, -20], top: 20}'])
scene('staggered_cubes', 'three tall cubes staggered across the path', ['{box: [600, 720, -100, 30], top: 20}', '{box: [950, 1070, -10, 120], top: 20}', '{box: [1300, 1420, -110, 20], top: 20}'], goal=(1900, 0))
scene('wall_across_0', 'a 500 m wall across the path, square to it', ['{wall: [[800, -250], [800, 250]], thickness: 10, top: 0}'])
c30, s30 = np.cos(np.radians(30)), np.sin(np.radians(30))
scene('wall_across_30', 'a 500 m wall across the path, 30° off square', [f'{{wall: [[{800-250*s30:.0f}, {-250*c30:.0f}], [{800+250*s30:.0f}, {250*c30:.0f}]], thickness: 10, top: 0}}'])
c60, s60 = np.cos(np.radians(60)), np.sin(np.radians(60))
scene('wall_across_60', 'a 500 m wall across the path, 60° off square', [f'{{wall: [[{800-250*s60:.0f}, {-250*c60:.0f}], [{800+250*s60:.0f}, {250*c60:.0f}]], thickness: 10, top: 0}}'])
scene('wall_alongside', 'a long wall parallel to the path, 60 m to the left', ['{wall: [[200, 60], [1400, 60]], thickness: 10, top: 0}'])
scene('corridor', 'a 200 m wide corridor of walls along the path', ['{wall: [[300, 100], [1300, 100]], thickness: 10, top: 0}', '{wall: [[300, -100], [1300, -100]], thickness: 10, top: 0}'])
scene('gap_in_wall', 'a wall across the path with a 200 m gap offset to the left', ['{wall: [[800, -600], [800, 50]], thickness: 10, top: 0}', '{wall: [[800, 250], [800, 600]], thickness: 10, top: 0}'], bounds=[-300, 1800, -800, 800])
scene('convex_corner', 'the convex corner of a large block across the path', ['{box: [700, 1300, -600, 40], top: 0}'], goal=(1500, -300), bounds=[-300, 1800, -900, 500])
scene('concave_corner', 'a wall across the path meeting a wall alongside it (an L, concave towards the vehicle)', ['{wall: [[900, -500], [900, 150]], thickness: 10, top: 0}', '{wall: [[300, 150], [900, 150]], thickness: 10, top: 0}'], goal=(1500, 0), bounds=[-300, 1800, -800, 600])
scene('u_trap', 'a small U-trap (400 m × 500 m) opening towards the start', ['{wall: [[900, -250], [900, 250]], thickness: 10, top: 0}', '{wall: [[600, 250], [900, 250]], thickness: 10, top: 0}', '{wall: [[600, -250], [900, -250]], thickness: 10, top: 0}'], goal=(1500, 0), dur=3000,
      expect='{outcome: goal, min_clearance: 5}')
scene('deep_u_goal_behind', 'a deep U (800 m) with the goal right behind its bottom', ['{wall: [[1100, -300], [1100, 300]], thickness: 10, top: 0}', '{wall: [[300, 300], [1100, 300]], thickness: 10, top: 0}', '{wall: [[300, -300], [1100, -300]], thickness: 10, top: 0}'], goal=(1250, 0), dur=7000, bounds=[-300, 1800, -800, 800])
scene('box_canyon', 'a narrow box canyon (140 m wide, 600 m long: longer than the sonar range)', ['{wall: [[900, -70], [900, 70]], thickness: 10, top: 0}', '{wall: [[300, 70], [900, 70]], thickness: 10, top: 0}', '{wall: [[300, -70], [900, -70]], thickness: 10, top: 0}'], goal=(1400, 0), dur=4000, bounds=[-300, 1800, -700, 700])
scene('double_u', 'a U-trap inside a larger U-trap, both opening towards the start', ['{wall: [[1300, -450], [1300, 450]], thickness: 10, top: 0}', '{wall: [[500, 450], [1300, 450]], thickness: 10, top: 0}', '{wall: [[500, -450], [1300, -450]], thickness: 10, top: 0}', '{wall: [[900, -180], [900, 180]], thickness: 10, top: 0}', '{wall: [[650, 180], [900, 180]], thickness: 10, top: 0}', '{wall: [[650, -180], [900, -180]], thickness: 10, top: 0}'], goal=(1700, 0), dur=10000, bounds=[-300, 2100, -900, 900])
scene('simple_maze', 'three staggered walls: a zig-zag maze', ['{wall: [[500, -500], [500, 250]], thickness: 10, top: 0}', '{wall: [[900, -250], [900, 500]], thickness: 10, top: 0}', '{wall: [[1300, -500], [1300, 250]], thickness: 10, top: 0}'], goal=(1700, 0), dur=4000, bounds=[-300, 2000, -600, 600])
rng = np.random.default_rng(7)
obs = []
while len(obs) < 14:
    cx, cy, r = rng.uniform(300, 1700), rng.uniform(-350, 350), rng.uniform(15, 45)
    if all(np.hypot(cx - a, cy - b) > r + rr + 90 for a, b, rr in obs):
        obs.append((cx, cy, r))
scene('cluttered_field', 'a random field of 14 pillars (numpy default_rng(7), at least 90 m apart)', [f'{{cylinder: [{a:.0f}, {b:.0f}, {r:.0f}], top: 0}}' for a, b, r in obs], goal=(2000, 0), dur=3000)
scene('goal_in_enclosure', 'the goal inside an enclosure whose opening faces away from the start', ['{wall: [[1000, -200], [1000, 200]], thickness: 10, top: 0}', '{wall: [[1000, 200], [1400, 200]], thickness: 10, top: 0}', '{wall: [[1000, -200], [1400, -200]], thickness: 10, top: 0}'], goal=(1200, 0), dur=3500, bounds=[-300, 1900, -700, 700])
scene('goal_behind_obstacle', 'the goal 60 m behind a tall cube', ['{box: [900, 1050, -100, 100], top: 0}'], goal=(1110, 0))
scene('start_facing_away', 'start facing away from the goal, a cube right beside the start', ['{box: [-60, 60, 60, 160], top: 0}'], start=(0, 0, 100, 270), goal=(1200, 0))
scene('thin_pillar', 'a thin pillar (3 m radius) between the side beams, on the path', ['{cylinder: [700, 5, 3], top: 0}'])
scene('flat_seabed', 'cruising 40 m above a flat seabed (holding-altitude stays idle)', [], seabed='{flat: 140}', expect='{outcome: goal, min_altitude: 20}')
scene('seabed_step', 'the seabed steps up from 150 m to 115 m across the path, 15 m below the vehicle', ['{box: [700, 1600, -800, 800], top: 115, name: step}'], seabed='{flat: 150}', expect='{outcome: goal, min_altitude: 10}')
scene('slope_15', 'a 15° seabed slope rising along the path, above the mission depth before the goal', [], seabed='{slope: {depth0: 400, gx: -0.268, gy: 0}}', goal=(1300, 0), gz=100, expect='{outcome: goal, visits: [S3], min_altitude: 10}')
scene('seamount', 'a seamount (heightmap) rising to 80 m depth on the path, above the vehicle at 100 m', [], goal=(1600, 0), bounds=[-300, 1900, -600, 600], seabed='{heightmap: {x0: 0, y0: -600, cell: 200, depths: [[250, 250, 250, 250, 250, 250, 250, 250, 250], [250, 250, 250, 250, 250, 250, 250, 250, 250], [250, 250, 250, 230, 200, 230, 250, 250, 250], [250, 250, 230, 160, 80, 160, 230, 250, 250], [250, 250, 250, 230, 200, 230, 250, 250, 250], [250, 250, 250, 250, 250, 250, 250, 250, 250], [250, 250, 250, 250, 250, 250, 250, 250, 250]]}}', expect='{outcome: goal, visits: [S3], min_altitude: 10}')
scene('trench', 'a 200 m deep trench across the path (the seabed drops away)', [], seabed='{heightmap: {x0: 0, y0: -600, cell: 200, depths: [[150, 150, 150, 350, 350, 150, 150, 150], [150, 150, 150, 350, 350, 150, 150, 150], [150, 150, 150, 350, 350, 150, 150, 150], [150, 150, 150, 350, 350, 150, 150, 150], [150, 150, 150, 350, 350, 150, 150, 150], [150, 150, 150, 350, 350, 150, 150, 150], [150, 150, 150, 350, 350, 150, 150, 150]]}}', expect='{outcome: goal, min_altitude: 10}')
scene('overhang', 'an overhanging block: from 60 m to 90 m depth, the vehicle passes beneath it', ['{box: [700, 900, -200, 200], top: 60, bottom: 90}'], expect='{outcome: goal, min_altitude: 10}')
scene('cube_on_seabed', 'a low cube on the seabed, its top 20 m below the vehicle', ['{box: [700, 850, -75, 75], top: 120}'], expect='{outcome: goal, visits: [S3], min_altitude: 10}')
scene('tall_wall_beyond_envelope', 'a wall from the seabed to the surface: it cannot be climbed over', ['{wall: [[800, -300], [800, 300]], thickness: 10, top: 0}'], expect='{outcome: goal, min_clearance: 5}')
scene('cross_current', 'a tall cube on the path and a 0.3 m/s current across it', ['{box: [700, 850, -75, 75], top: 20}'], extra='current: [0, 0.3, 0]')
scene('sonar_noise_dropouts', 'a tall cube on the path, sonars with 2 m noise and 5% dropouts', ['{box: [700, 850, -75, 75], top: 20}'], extra='sonar: {noise: 2.0, dropout: 0.05}')
scene('reduced_sonar_range', 'a tall cube on the path, the forward sonars reduced to 70 m', ['{box: [700, 850, -75, 75], top: 20}'], extra='sonar: {range: 70}')
