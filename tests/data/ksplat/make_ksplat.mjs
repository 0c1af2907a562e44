// Converts a .ply (or .splat) to .ksplat with mkkellogg's own code (@mkkellogg/gaussian-splats-3d,
// the SplatBufferGenerator its util/create-ksplat.js uses), so the fixtures here are the viewer's
// files, not ours. Usage (the package installed with npm into DIR):
//   node make_ksplat.mjs DIR IN.ply OUT.ksplat LEVEL SH_DEGREE [SECTION_SIZE=0] [ALPHA_THRESHOLD=0]
// SECTION_SIZE 0 is one section (create-ksplat's default); ALPHA_THRESHOLD 0 keeps every splat
// (create-ksplat's default of 1 drops splats whose opacity byte is 0).
import * as fs from 'fs';
import * as path from 'path';
import { pathToFileURL } from 'url';

const [dir, input, output, level, degree, sectionSize = '0', alphaThreshold = '0'] = process.argv.slice(2);
if (!output) {
  console.error('usage: node make_ksplat.mjs NPM_DIR IN OUT LEVEL SH_DEGREE [SECTION_SIZE] [ALPHA_THRESHOLD]');
  process.exit(2);
}
const pkg = path.join(dir, 'node_modules', '@mkkellogg', 'gaussian-splats-3d');
const G = await import(pathToFileURL(path.join(pkg, 'build', 'gaussian-splats-3d.module.js')).href);
const data = fs.readFileSync(input);
const buffer = data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength);
const format = G.LoaderUtils.sceneFormatFromPath(input.toLowerCase());
const splats = format === G.SceneFormat.Ply ? G.PlyParser.parseToUncompressedSplatArray(buffer, parseInt(degree))
                                            : G.SplatParser.parseStandardSplatToUncompressedSplatArray(buffer);
const generator = G.SplatBufferGenerator.getStandardGenerator(parseInt(alphaThreshold), parseInt(level),
                                                              parseInt(sectionSize));
const splatBuffer = generator.generateFromUncompressedSplatArray(splats);
fs.writeFileSync(output, Buffer.from(splatBuffer.bufferData));
const version = JSON.parse(fs.readFileSync(path.join(pkg, 'package.json'))).version;
console.log(`${output}: ${splatBuffer.getSplatCount()} splats, level ${level}, SH degree ${degree}, ` +
            `${splatBuffer.sections.length} section(s), @mkkellogg/gaussian-splats-3d ${version}`);
