//! Collision checking of a robot against a scene of obstacles (section 10.3), on parry.
