// The contact points of one collision object, from the dispatcher's manifolds
// (private header): the F/T sensor's balance and the replays' contact list.
#pragma once

#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

namespace fitbench::scenes {

// Calls f(point, on_a) for every manifold point touching `body`; on_a: `body`
// is the manifold's A. Bullet's normal points from B to A (the impulse acts on
// A along +n).
template <class F>
void forEachContactOf(btCollisionDispatcher& dispatcher, const btCollisionObject* body, F&& f) {
  for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* man = dispatcher.getManifoldByIndexInternal(i);
    const bool on_a = man->getBody0() == body;
    if (!on_a && man->getBody1() != body) continue;
    for (int k = 0; k < man->getNumContacts(); ++k) f(man->getContactPoint(k), on_a);
  }
}

}  // namespace fitbench::scenes
