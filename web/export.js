// Exports of the open trial: the three maps as PNG, the statistics and series as CSV, the
// results as JSON. Everything is made in the page and saved through a download link.

/**
 * Saves a blob under a file name.
 * @param {Blob} blob
 * @param {string} fileName
 */
export function download(blob, fileName) {
  const url = URL.createObjectURL(blob);
  const link = document.createElement('a');
  link.href = url;
  link.download = fileName;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/**
 * A canvas as a PNG blob.
 * @param {HTMLCanvasElement} canvas
 * @returns {Promise<Blob>}
 */
export function canvasPng(canvas) {
  return new Promise((resolve, reject) => {
    canvas.toBlob((blob) => (blob === null ? reject(new Error('the maps could not be encoded as PNG')) : resolve(blob)), 'image/png');
  });
}

/**
 * Columnar series as CSV: one column per key, one row per frame.
 * @param {Record<string, ArrayLike<number>>} columns
 * @returns {string}
 */
export function seriesCsv(columns) {
  const keys = Object.keys(columns);
  const length = Math.max(0, ...keys.map((k) => columns[k].length));
  const lines = [keys.join(',')];
  for (let i = 0; i < length; i += 1) {
    lines.push(keys.map((k) => {
      const v = columns[k][i];
      return Number.isFinite(v) ? String(v) : '';
    }).join(','));
  }
  return `${lines.join('\n')}\n`;
}

/** File-name stem of a trial. @param {string} fileName */
export function stem(fileName) {
  return fileName.replace(/^.*[\\/]/, '').replace(/\.[^.]*$/, '') || 'trial';
}
