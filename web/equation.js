// The lecture's illumination equation (spec, "The illumination equation")
// written out with the numbers of the selected light and material, as the
// library reads them: the spec's defaults and the metal/plastic presets.
'use strict';

const fmt = (v) => (Array.isArray(v) ? '[' + v.map(fmt).join(', ') + ']' : (+v).toFixed(3).replace(/\.?0+$/, '') || '0');

// The coefficients a material has after its defaults and preset.
function effectiveMaterial(m) {
  const model = m.model || 'blinn-phong';
  let kd = [0.8, 0.8, 0.8], ks = [0, 0, 0];
  if (m.preset === 'metal' && m.color) { kd = m.color; ks = [1, 1, 1]; }
  if (m.preset === 'plastic' && m.color) { kd = m.color; ks = m.color; }
  kd = m.kd || kd;
  ks = m.ks || ks;
  const ka = m.ka || (m.preset && m.color && !m.kd ? m.color : kd);
  return { model, kd, ks, ka, shininess: m.shininess ?? 32, roughness: m.roughness ?? 0.5,
           metallic: m.metallic ?? 0, base_color: m.base_color || [0.8, 0.8, 0.8] };
}

function attenuationText(light) {
  if (light.type === 'directional' || light.type === 'ambient') return 'f_att = 1';
  const [kc, kl, kq] = light.attenuation || [1, 0, 0];
  return `f_att = 1 / (${fmt(kc)} + ${fmt(kl)} d + ${fmt(kq)} d²)`;
}

function spotText(light) {
  if (light.type !== 'spot') return 'spot = 1';
  return `spot = max(-s·dir, 0)^${fmt(light.exponent ?? 0)} inside ${fmt(light.cutoff ?? 45)}°, else 0`;
}

function specularText(mat) {
  if (mat.model === 'lambert') return 'S = 0 (Lambert)';
  if (mat.model === 'phong') return `S = max(r·v, 0)^${fmt(mat.shininess)}  (Phong)`;
  if (mat.model === 'blinn-phong') return `S = max(n·h, 0)^${fmt(mat.shininess)}  (Blinn-Phong)`;
  return `Cook-Torrance: bracket = π f_r(s,v) max(n·s,0), GGX α = ${fmt(Math.max(mat.roughness ** 2, 1e-3))},\n` +
         `  F0 = mix(0.04, ${fmt(mat.base_color)}, ${fmt(mat.metallic)})`;
}

function fogText(fog) {
  if (!fog || fog.mode === 'none' || !fog.mode) return 'no fog: final = I';
  const zf = fog.mode === 'linear' ? `clamp((${fmt(fog.end ?? 20)} - z) / (${fmt(fog.end ?? 20)} - ${fmt(fog.start ?? 5)}), 0, 1)`
           : fog.mode === 'exp' ? `exp(-${fmt(fog.density ?? 0.1)} z)` : `exp(-(${fmt(fog.density ?? 0.1)} z)²)`;
  return `fog (${fog.mode}): f = ${zf}\nfinal = f I + (1 - f) ${fmt(fog.color || [0.7, 0.7, 0.7])}`;
}

function equationText(scene, lightIndex, materialName) {
  const light = (scene.lights || [])[lightIndex] || { type: 'directional (default)' };
  const mat = effectiveMaterial((scene.materials || {})[materialName] || {});
  const I_light = (light.color || [1, 1, 1]).map((c) => c * (light.intensity ?? 1));
  const bracket = mat.model === 'cook-torrance' ? 'π f_r(s,v) max(n·s,0)' : `${fmt(mat.kd)} max(n·s,0) + ${fmt(mat.ks)} S`;
  return [
    'I = I_a k_a + Σ_lights f_att · spot · I_light · (k_d max(n·s,0) + k_s S)',
    '',
    `I_a = ${fmt(scene.ambient || [0.1, 0.1, 0.1])}   k_a = ${fmt(mat.model === 'cook-torrance' ? (scene.materials?.[materialName]?.ka || mat.base_color) : mat.ka)}`,
    `light ${lightIndex} (${light.type}): I_light = ${fmt(I_light)}`,
    `  ${attenuationText(light)}`,
    `  ${spotText(light)}`,
    `material "${materialName}": ${bracket}`,
    `  ${specularText(mat)}`,
    `shading: ${scene.shading || 'phong'}`,
    fogText(scene.fog),
  ].join('\n');
}
