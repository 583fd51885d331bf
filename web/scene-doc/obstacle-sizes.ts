/**
 * The paper's two obstacle types in three sizes, the same as the core's scene generator
 * (`rust-core/core/src/sim/scene_gen.rs`: `CYLINDER_RADII`, `BOX_SIZES`).
 */
export type SizeClass = 'small' | 'medium' | 'large';
export const SIZE_CLASSES: readonly SizeClass[] = ['small', 'medium', 'large'];

/** Cylinder radius per size class, m. */
export const CYLINDER_RADII: Record<SizeClass, number> = { small: 0.3, medium: 0.6, large: 1.0 };
/** Box full extents per size class, m. */
export const BOX_SIZES: Record<SizeClass, [number, number]> = { small: [0.6, 0.6], medium: [1.2, 0.8], large: [2.0, 1.2] };
