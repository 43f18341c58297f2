# Gains on the (B, G, R) channels before the colour boxes apply. (0.2 .. 5)
white_balance: [1, 1, 1]
colour:
  red:
    # L* (lightness) interval of red after white balance. (0 .. 100)
    l: [12, 75]
    # a* (green - red) interval of red after white balance. (-128 .. 128)
    a: [30, 100]
    # b* (blue - yellow) interval of red after white balance. (-128 .. 128)
    b: [12, 62]
  green:
    # L* (lightness) interval of green after white balance. (0 .. 100)
    l: [20, 95]
    # a* (green - red) interval of green after white balance. (-128 .. 128)
    a: [-100, -28]
    # b* (blue - yellow) interval of green after white balance. (-128 .. 128)
    b: [15, 85]
  blue:
    # L* (lightness) interval of blue after white balance. (0 .. 100)
    l: [5, 65]
    # a* (green - red) interval of blue after white balance. (-128 .. 128)
    a: [5, 75]
    # b* (blue - yellow) interval of blue after white balance. (-128 .. 128)
    b: [-115, -30]
  yellow:
    # L* (lightness) interval of yellow after white balance. (0 .. 100)
    l: [40, 100]
    # a* (green - red) interval of yellow after white balance. (-128 .. 128)
    a: [-30, 12]
    # b* (blue - yellow) interval of yellow after white balance. (-128 .. 128)
    b: [40, 115]
  orange:
    # L* (lightness) interval of orange after white balance. (0 .. 100)
    l: [30, 92]
    # a* (green - red) interval of orange after white balance. (-128 .. 128)
    a: [15, 62]
    # b* (blue - yellow) interval of orange after white balance. (-128 .. 128)
    b: [35, 95]
shape:
  disc:
    # Largest ellipse variance (spread of the contour's Mahalanobis radius) of a small disc. (0 .. 1)
    max_ellipse_variance: 0.12
    # Largest eccentricity of the region's inertia ellipse of a small disc. (0 .. 1)
    max_eccentricity: 0.8
    # Smallest solidity (area / convex hull area) of a small disc. (0 .. 1)
    min_solidity: 0.88
    # Smallest convexity (convex hull perimeter / contour perimeter) of a small disc. (0 .. 1)
    min_convexity: 0.85
    # Measured / expected diameter of a small disc (the expected one from the altitude). (0 .. 10)
    size_ratio: [0.65, 1.5]
  large:
    # Smallest length / width of a large object. (1 .. 100)
    min_elongation: 3
    # Smallest solidity of a large object. (0 .. 1)
    min_solidity: 0.8
    # Measured / expected width of a large object. (0 .. 10)
    width_ratio: [0.5, 2]
    # Largest measured / expected length of a large object. (0 .. 10)
    max_length_ratio: 1.4
size:
  # Diameter of a small disc. [m] (0.01 .. 10)
  small_diameter_m: 0.2
  # Length of a large object. [m] (0.01 .. 20)
  large_length_m: 2
  # Width of a large object. [m] (0.01 .. 10)
  large_width_m: 0.15
search:
  # The coarse search samples one pixel in this many, in both directions. [px] (1 .. 16)
  coarse_step_px: 4
  # Connected coarse samples of one colour that make a candidate. (1 .. 100)
  coarse_min_samples: 2
  # Side of the square of the opening and closing at full resolution. [px] (1 .. 15)
  morphology_px: 3
